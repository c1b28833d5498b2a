#include "offscreen.h"

#include "gl.h"

#include <GL/osmesa.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rockdem::render {

OffscreenContext::OffscreenContext(int width, int height)
    : width_(width), height_(height), buffer_(std::size_t(width) * std::size_t(height) * 4) {
    // Drivers other than llvmpipe and softpipe crash inside context creation.
    if (const char* driver = std::getenv("GALLIUM_DRIVER"); driver && std::strcmp(driver, "llvmpipe") != 0 &&
                                                            std::strcmp(driver, "softpipe") != 0)
        throw std::runtime_error(std::string("GALLIUM_DRIVER=") + driver + " is not usable offscreen: unset it or use llvmpipe");
    const int attributes[] = {OSMESA_FORMAT,      OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                              OSMESA_PROFILE,     OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                              OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_) throw std::runtime_error("OSMesa could not create an OpenGL 3.3 core context");
    make_current();
}

OffscreenContext::~OffscreenContext() {
    if (context_) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void OffscreenContext::make_current() {
    if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
        throw std::runtime_error("OSMesaMakeCurrent failed");
}

Image OffscreenContext::read_pixels() const {
    glFinish();
    Image image;
    image.width = width_;
    image.height = height_;
    image.rgba.resize(buffer_.size());
    const std::size_t row = std::size_t(width_) * 4;
    for (int y = 0; y < height_; ++y)
        std::memcpy(image.rgba.data() + std::size_t(y) * row, buffer_.data() + std::size_t(height_ - 1 - y) * row, row);
    return image;
}

}  // namespace rockdem::render
