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
    // The bytes so far (header and whole frames), and going on from those of an animation of
    // the same size and delay: a resumed run's GIF is the one it would have made unbroken.
    const std::string& bytes_so_far() const;
    void continue_from(std::string bytes);
    std::string finish();          // the GIF bytes

private:
    struct State;
    State* state_;
};

}  // namespace rockdem::render
