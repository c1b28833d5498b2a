// An OSMesa offscreen OpenGL 3.3 core context (software rendering: no display, no GPU)
// that owns its RGBA framebuffer.
#pragma once

#include <cstdint>
#include <vector>

namespace rockdem::render {

// Pixels, top row first, RGBA 8 bits per channel.
struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
};

class OffscreenContext {
public:
    OffscreenContext(int width, int height);  // throws std::runtime_error if no context can be made
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    void make_current();
    Image read_pixels() const;  // finishes GL work first

private:
    void* context_ = nullptr;  // OSMesaContext
    int width_, height_;
    std::vector<std::uint8_t> buffer_;  // bottom row first, as OSMesa writes it
};

}  // namespace rockdem::render
