#include "png.h"

#include <zlib.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace {

// Level 1 with run-length matching only: rendered frames are mostly flat colour, where
// Z_RLE compresses nearly as well as full matching at a fraction of the time.
unsigned char* zlib_compress(unsigned char* data, int length, int* out_length, int /*quality*/) {
    z_stream stream{};
    if (deflateInit2(&stream, 1, Z_DEFLATED, 15, 8, Z_RLE) != Z_OK) return nullptr;
    const uLong bound = deflateBound(&stream, uLong(length));
    auto* out = static_cast<unsigned char*>(std::malloc(bound));
    stream.next_in = data;
    stream.avail_in = uInt(length);
    stream.next_out = out;
    stream.avail_out = uInt(bound);
    const int status = out ? deflate(&stream, Z_FINISH) : Z_MEM_ERROR;
    deflateEnd(&stream);
    if (status != Z_STREAM_END) {
        std::free(out);
        return nullptr;
    }
    *out_length = int(stream.total_out);
    return out;
}

}  // namespace

// libstb holds stb_image_write compiled with its own deflate; this static copy uses zlib.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBIW_ZLIB_COMPRESS zlib_compress
#include <stb/stb_image_write.h>

#include <stb/stb_image.h>  // implementation in libstb

#include <cstdio>  // jpeglib.h needs FILE
#include <cstdlib>
#include <jpeglib.h>

namespace rockdem::render {

std::string encode_png(const Image& image) {
    std::string bytes;
    stbi_write_force_png_filter = 2;  // "up": cheap, and suits frames of flat colour
    const auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
    };
    // Frames are opaque: RGB, a quarter less to filter and deflate than RGBA.
    std::vector<std::uint8_t> rgb(std::size_t(image.width) * std::size_t(image.height) * 3);
    for (std::size_t p = 0, n = rgb.size() / 3; p < n; ++p) {
        rgb[3 * p] = image.rgba[4 * p];
        rgb[3 * p + 1] = image.rgba[4 * p + 1];
        rgb[3 * p + 2] = image.rgba[4 * p + 2];
    }
    if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, rgb.data(), image.width * 3))
        throw std::runtime_error("PNG encoding failed");
    return bytes;
}

std::string encode_jpeg(const Image& image, int quality) {
    jpeg_compress_struct compress{};
    jpeg_error_mgr errors{};
    compress.err = jpeg_std_error(&errors);
    errors.error_exit = [](j_common_ptr) { throw std::runtime_error("JPEG encoding failed"); };
    jpeg_create_compress(&compress);
    unsigned char* buffer = nullptr;
    unsigned long size = 0;
    jpeg_mem_dest(&compress, &buffer, &size);
    compress.image_width = JDIMENSION(image.width);
    compress.image_height = JDIMENSION(image.height);
    compress.input_components = 4;
    compress.in_color_space = JCS_EXT_RGBA;
    jpeg_set_defaults(&compress);
    jpeg_set_quality(&compress, quality, TRUE);
    compress.dct_method = JDCT_IFAST;
    jpeg_start_compress(&compress, TRUE);
    for (int row = 0; row < image.height; ++row) {
        JSAMPROW line = const_cast<JSAMPROW>(image.rgba.data() + std::size_t(row) * std::size_t(image.width) * 4);
        jpeg_write_scanlines(&compress, &line, 1);
    }
    jpeg_finish_compress(&compress);
    jpeg_destroy_compress(&compress);
    std::string bytes(reinterpret_cast<const char*>(buffer), size);
    std::free(buffer);
    return bytes;
}

PngFacts png_facts(const std::string& bytes) {
    PngFacts f;
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    int channels = 0;
    if (bytes.size() < 8 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return f;
    if (!stbi_info_from_memory(data, int(bytes.size()), &f.width, &f.height, &channels)) return f;
    f.png = true;
    f.bits = stbi_is_16_bit_from_memory(data, int(bytes.size())) ? 16 : 8;
    return f;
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
