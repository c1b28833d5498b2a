// One render job: an offscreen context, an ImGui context with a TrueType font, ImGui's
// OpenGL3 backend and the instanced disk/segment layer. A frame is: begin(), fill `disks`,
// `segments` and the draw list, finish() -> pixels. Same inputs, same pixels.
#pragma once

#include "offscreen.h"
#include "primitives.h"

#include <imgui.h>

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace rockdem::render {

struct Fonts {
    ImFont* body = nullptr;   // labels, ticks
    ImFont* title = nullptr;  // titles
};

class Canvas {
public:
    Canvas(int width, int height);  // throws std::runtime_error (no context, no font)
    ~Canvas();
    Canvas(const Canvas&) = delete;
    Canvas& operator=(const Canvas&) = delete;

    int width() const { return context_.width(); }
    int height() const { return context_.height(); }
    const Fonts& fonts() const { return fonts_; }

    // Starts a frame; the returned list draws over the disk/segment layer. ImGui's current
    // context is one global: from begin() to finish() this canvas holds the one render lock, so
    // canvases in several threads (two runs at once from Python) draw in turn.
    ImDrawList* begin();
    // The same, with `input` setting ImGui's IO (mouse, keys, text) for the frame first.
    ImDrawList* begin(const std::function<void(ImGuiIO&)>& input);
    Image finish(std::uint32_t background = 0xffffffff);

    std::vector<DiskInstance> disks;
    std::vector<SegmentInstance> segments;
    ImVec4 clip{0, 0, 1e9f, 1e9f};  // the disk/segment layer's clip rectangle (x0, y0, x1, y1), pixels

private:
    OffscreenContext context_;
    ImGuiContext* imgui_ = nullptr;
    ImVector<ImWchar> glyph_ranges_;  // must outlive the font atlas
    Fonts fonts_;
    std::unique_ptr<PrimitiveRenderer> primitives_;
    std::unique_lock<std::mutex> frame_lock_;  // held from begin() to finish()
};

// The DejaVu font rockdem draws its labels with (Debian fonts-dejavu-core).
std::string font_path();

}  // namespace rockdem::render
