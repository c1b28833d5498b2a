// An animated GIF from rendered frames, with giflib (Debian libgif-dev). Colours are mapped
// to one fixed palette (a 6 × 7 × 6 colour cube and a grey ramp), nearest colour, no
// dithering: the same frames give the same bytes.
#pragma once

#include "offscreen.h"

#include <string>

namespace rockdem::render {

class GifAnimation {
public:
    GifAnimation(int width, int height, int delay_centiseconds);
    ~GifAnimation();
    GifAnimation(const GifAnimation&) = delete;
    GifAnimation& operator=(const GifAnimation&) = delete;

    void add(const Image& frame);  // frames are scaled down by an integer factor to width × height
    std::string finish();          // the GIF bytes

private:
    struct State;
    State* state_;
};

}  // namespace rockdem::render
