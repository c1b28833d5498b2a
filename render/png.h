// PNG encoding with stb_image_write, its deflate replaced by zlib at level 1 (a 1280 × 960
// frame: ≈120 ms against 230–430 ms with stb's own; stack-notes.md). Deterministic bytes.
#pragma once

#include "offscreen.h"

#include <string>

namespace rockdem::render {

std::string encode_png(const Image& image);
Image decode_png(const std::string& bytes);  // for the snapshot tests; throws on bad data

}  // namespace rockdem::render
