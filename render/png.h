// PNG encoding with stb_image_write, its deflate replaced by zlib at level 1 (a 1280 × 960
// frame: ≈120 ms against 230–430 ms with stb's own; stack-notes.md). Deterministic bytes.
#pragma once

#include "offscreen.h"

#include <string>

namespace rockdem::render {

std::string encode_png(const Image& image);
// JPEG (quality 1–100) for frames that must travel fast (`rockdem serve`): libjpeg-turbo's SIMD
// encoder, several times faster than stb's and ≈10× smaller than the PNG.
std::string encode_jpeg(const Image& image, int quality);
Image decode_png(const std::string& bytes);  // RGBA whatever the file's channels; throws on bad data
// What a PNG's header says: whether the bytes are a PNG, its size and its bits per channel.
struct PngFacts {
    bool png = false;
    int width = 0, height = 0, bits = 8;
};
PngFacts png_facts(const std::string& bytes);

}  // namespace rockdem::render
