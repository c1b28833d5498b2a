#include "animation.h"

#include <gif_lib.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <vector>

namespace rockdem::render {

namespace {

constexpr int reds = 6, greens = 7, blues = 6, cube = reds * greens * blues;  // 252
constexpr int greys = 256 - cube;

struct Palette {
    std::array<GifColorType, 256> colors{};
    std::array<std::uint8_t, 32 * 32 * 32> lookup{};  // 5 bits per channel -> palette index

    Palette() {
        int k = 0;
        for (int r = 0; r < reds; ++r)
            for (int g = 0; g < greens; ++g)
                for (int b = 0; b < blues; ++b)
                    colors[k++] = {GifByteType(r * 255 / (reds - 1)), GifByteType(g * 255 / (greens - 1)), GifByteType(b * 255 / (blues - 1))};
        for (int i = 0; i < greys; ++i) {
            const auto v = GifByteType((i + 1) * 255 / (greys + 1));
            colors[k++] = {v, v, v};
        }
        for (int r = 0; r < 32; ++r)
            for (int g = 0; g < 32; ++g)
                for (int b = 0; b < 32; ++b) {
                    const int R = r * 255 / 31, G = g * 255 / 31, B = b * 255 / 31;
                    int best = 0, distance = 1 << 30;
                    for (int c = 0; c < 256; ++c) {
                        const int dr = R - colors[c].Red, dg = G - colors[c].Green, db = B - colors[c].Blue;
                        const int d = 3 * dr * dr + 4 * dg * dg + 2 * db * db;
                        if (d < distance) { distance = d; best = c; }
                    }
                    lookup[(r << 10) | (g << 5) | b] = std::uint8_t(best);
                }
    }
};

const Palette& palette() {
    static const Palette p;
    return p;
}

int write_to_string(GifFileType* gif, const GifByteType* data, int length) {
    static_cast<std::string*>(gif->UserData)->append(reinterpret_cast<const char*>(data), std::size_t(length));
    return length;
}

}  // namespace

struct GifAnimation::State {
    int width, height, delay;
    std::string bytes;
    GifFileType* gif = nullptr;
    ColorMapObject* map = nullptr;
    bool started = false;
};

GifAnimation::GifAnimation(int width, int height, int delay) : state_(new State{width, height, delay, {}, nullptr, nullptr, false}) {
    int error = 0;
    state_->gif = EGifOpen(&state_->bytes, write_to_string, &error);
    if (!state_->gif) throw std::runtime_error(std::string("giflib: ") + GifErrorString(error));
    state_->map = GifMakeMapObject(256, palette().colors.data());
    EGifSetGifVersion(state_->gif, true);
    if (EGifPutScreenDesc(state_->gif, width, height, 8, 0, state_->map) == GIF_ERROR) throw std::runtime_error("giflib: screen");
    // Loop forever (NETSCAPE2.0 application extension).
    const GifByteType application[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
    const GifByteType loop[] = {1, 0, 0};
    EGifPutExtensionLeader(state_->gif, APPLICATION_EXT_FUNC_CODE);
    EGifPutExtensionBlock(state_->gif, sizeof application, application);
    EGifPutExtensionBlock(state_->gif, sizeof loop, loop);
    EGifPutExtensionTrailer(state_->gif);
}

GifAnimation::~GifAnimation() {
    if (state_->gif) EGifCloseFile(state_->gif, nullptr);
    if (state_->map) GifFreeMapObject(state_->map);
    delete state_;
}

void GifAnimation::add(const Image& frame) {
    const int w = state_->width, h = state_->height;
    const int step = std::max(1, std::max((frame.width + w - 1) / w, (frame.height + h - 1) / h));
    std::vector<GifByteType> indices(std::size_t(w) * std::size_t(h), GifByteType(cube + greys - 1));
    const Palette& p = palette();
    for (int y = 0; y < h && y * step < frame.height; ++y)
        for (int x = 0; x < w && x * step < frame.width; ++x) {
            // Box filter over step × step source pixels.
            int r = 0, g = 0, b = 0, n = 0;
            for (int sy = y * step; sy < std::min(frame.height, (y + 1) * step); ++sy)
                for (int sx = x * step; sx < std::min(frame.width, (x + 1) * step); ++sx) {
                    const std::uint8_t* px = frame.rgba.data() + (std::size_t(sy) * frame.width + sx) * 4;
                    r += px[0]; g += px[1]; b += px[2]; ++n;
                }
            r /= n; g /= n; b /= n;
            indices[std::size_t(y) * w + x] = p.lookup[((r >> 3) << 10) | ((g >> 3) << 5) | (b >> 3)];
        }
    GraphicsControlBlock control{};
    control.DelayTime = state_->delay;
    control.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType extension[4];
    const std::size_t length = EGifGCBToExtension(&control, extension);
    EGifPutExtension(state_->gif, GRAPHICS_EXT_FUNC_CODE, int(length), extension);
    if (EGifPutImageDesc(state_->gif, 0, 0, w, h, false, nullptr) == GIF_ERROR) throw std::runtime_error("giflib: image");
    for (int y = 0; y < h; ++y)
        if (EGifPutLine(state_->gif, indices.data() + std::size_t(y) * w, w) == GIF_ERROR) throw std::runtime_error("giflib: line");
}

const std::string& GifAnimation::bytes_so_far() const { return state_->bytes; }

// giflib keeps no state across frames but the file's header, which is the same bytes for the
// same size and delay: the saved bytes take the place of the new header.
void GifAnimation::continue_from(std::string bytes) { state_->bytes = std::move(bytes); }

std::string GifAnimation::finish() {
    int error = 0;
    EGifCloseFile(state_->gif, &error);
    state_->gif = nullptr;
    return state_->bytes;
}

}  // namespace rockdem::render
