// The cheap path for many disks and contacts: instanced quads, one draw call each for all
// disks and all segments, shaded in the fragment shader (anti-aliased edge, outline), drawn
// under the ImGui layer. Plain ImDrawList circles cost 4–5 s a frame for 100,000 disks
// through llvmpipe (../shared/docs/stack-notes.md).
#pragma once

#include <cstdint>
#include <vector>

namespace rockdem::render {

// Pixel coordinates, origin top left; colours 0xAABBGGRR (ImGui's IM_COL32 layout).
struct DiskInstance {
    float x, y, radius;
    std::uint32_t color;
};

struct SegmentInstance {
    float x0, y0, x1, y1, width;
    std::uint32_t color;
};

class PrimitiveRenderer {
public:
    PrimitiveRenderer();  // needs a current GL 3.3 context
    ~PrimitiveRenderer();
    PrimitiveRenderer(const PrimitiveRenderer&) = delete;
    PrimitiveRenderer& operator=(const PrimitiveRenderer&) = delete;

    // Draws within the clip rectangle (pixels, top left and bottom right).
    void draw(const std::vector<DiskInstance>& disks, const std::vector<SegmentInstance>& segments, int width, int height,
              float clip_x0, float clip_y0, float clip_x1, float clip_y1);

private:
    unsigned disk_program_ = 0, segment_program_ = 0;
    unsigned vao_ = 0, corner_buffer_ = 0, disk_buffer_ = 0, segment_buffer_ = 0;
};

}  // namespace rockdem::render
