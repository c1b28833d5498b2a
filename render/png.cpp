#include "png.h"

#include <zlib.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace {

unsigned char* zlib_compress(unsigned char* data, int length, int* out_length, int /*quality*/) {
    uLongf size = compressBound(uLong(length));
    auto* out = static_cast<unsigned char*>(std::malloc(size));
    if (!out || compress2(out, &size, data, uLong(length), 1) != Z_OK) {
        std::free(out);
        return nullptr;
    }
    *out_length = int(size);
    return out;
}

}  // namespace

// libstb holds stb_image_write compiled with its own deflate; this static copy uses zlib.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBIW_ZLIB_COMPRESS zlib_compress
#include <stb/stb_image_write.h>

#include <stb/stb_image.h>  // implementation in libstb

namespace rockdem::render {

std::string encode_png(const Image& image) {
    std::string bytes;
    const auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
    };
    if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 4, image.rgba.data(), image.width * 4))
        throw std::runtime_error("PNG encoding failed");
    return bytes;
}

Image decode_png(const std::string& bytes) {
    int w = 0, h = 0, channels = 0;
    unsigned char* pixels = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()), int(bytes.size()), &w,
                                                  &h, &channels, 4);
    if (!pixels) throw std::runtime_error("not a PNG image");
    Image image{w, h, std::vector<std::uint8_t>(pixels, pixels + std::size_t(w) * std::size_t(h) * 4)};
    stbi_image_free(pixels);
    return image;
}

}  // namespace rockdem::render
