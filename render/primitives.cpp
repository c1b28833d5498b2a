#include "primitives.h"

#include "gl.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rockdem::render {

namespace {

const char* disk_vertex = R"(#version 330 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec3 centre_radius;
layout(location = 2) in vec4 colour;
uniform vec2 viewport;
out vec2 local;
out float radius;
out vec4 fill;
void main() {
    radius = centre_radius.z;
    local = corner * (radius + 1.0);
    vec2 pixel = centre_radius.xy + local;
    gl_Position = vec4(pixel.x / viewport.x * 2.0 - 1.0, 1.0 - pixel.y / viewport.y * 2.0, 0.0, 1.0);
    fill = colour;
})";

const char* disk_fragment = R"(#version 330 core
in vec2 local;
in float radius;
in vec4 fill;
out vec4 colour;
void main() {
    float d = length(local);
    float alpha = clamp(radius + 0.5 - d, 0.0, 1.0);
    if (alpha <= 0.0) discard;
    // A darker rim once a disk is big enough on screen to show one.
    float rim = radius >= 3.0 ? clamp(d - (radius - 1.2), 0.0, 1.0) : 0.0;
    colour = vec4(mix(fill.rgb, fill.rgb * 0.45, rim), fill.a * alpha);
})";

const char* segment_vertex = R"(#version 330 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec4 ends;
layout(location = 2) in float width;
layout(location = 3) in vec4 colour;
uniform vec2 viewport;
out float across;
out float half_width;
out vec4 fill;
void main() {
    vec2 a = ends.xy, b = ends.zw;
    vec2 along = b - a;
    float len = max(length(along), 1e-6);
    vec2 normal = vec2(-along.y, along.x) / len;
    half_width = 0.5 * width;
    across = corner.y * (half_width + 1.0);
    vec2 pixel = a + along * (corner.x * 0.5 + 0.5) + normal * across;
    gl_Position = vec4(pixel.x / viewport.x * 2.0 - 1.0, 1.0 - pixel.y / viewport.y * 2.0, 0.0, 1.0);
    fill = colour;
})";

const char* segment_fragment = R"(#version 330 core
in float across;
in float half_width;
in vec4 fill;
out vec4 colour;
void main() {
    float alpha = clamp(half_width + 0.5 - abs(across), 0.0, 1.0);
    if (alpha <= 0.0) discard;
    colour = vec4(fill.rgb, fill.a * alpha);
})";

unsigned compile(GLenum kind, const char* source) {
    const GLuint shader = glCreateShader(kind);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024];
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("shader does not compile: ") + log);
    }
    return shader;
}

unsigned link(const char* vertex, const char* fragment) {
    const GLuint program = glCreateProgram();
    const GLuint v = compile(GL_VERTEX_SHADER, vertex), f = compile(GL_FRAGMENT_SHADER, fragment);
    glAttachShader(program, v);
    glAttachShader(program, f);
    glLinkProgram(program);
    glDeleteShader(v);
    glDeleteShader(f);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) throw std::runtime_error("shader program does not link");
    return program;
}

// Instanced quads in draws of at most `batch` instances, each uploaded alone and flushed, in
// order (the same pixels as one draw): llvmpipe bins every primitive of a frame until it is
// flushed, 820 bytes per disk (66 MB in one frame of 80,000 disks, heaptrack), and holds a copy
// of each buffer's data. Flushed per batch this is capped near 54 MB whatever the number of
// disks, at a cost per flush: batches of 16,384 cut the 80,000-disk run's peak by 39 MB but
// slowed a 100,000-disk frame from 104-109 to 129-140 ms. `point` sets the instance attributes
// to the bound buffer's start.
template <typename Instance, typename Point>
void draw_in_batches(unsigned buffer, const std::vector<Instance>& instances, Point point) {
    constexpr std::size_t batch = 65536;
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    point();
    for (std::size_t first = 0; first < instances.size(); first += batch) {
        const std::size_t count = std::min(batch, instances.size() - first);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(count * sizeof(Instance)), instances.data() + first, GL_STREAM_DRAW);
        glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(count));
        glFlush();
    }
}

}  // namespace

PrimitiveRenderer::PrimitiveRenderer() {
    disk_program_ = link(disk_vertex, disk_fragment);
    segment_program_ = link(segment_vertex, segment_fragment);
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &corner_buffer_);
    glGenBuffers(1, &disk_buffer_);
    glGenBuffers(1, &segment_buffer_);
    const float corners[] = {-1, -1, 1, -1, -1, 1, 1, 1};
    glBindBuffer(GL_ARRAY_BUFFER, corner_buffer_);
    glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
}

PrimitiveRenderer::~PrimitiveRenderer() {
    glDeleteBuffers(1, &segment_buffer_);
    glDeleteBuffers(1, &disk_buffer_);
    glDeleteBuffers(1, &corner_buffer_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(segment_program_);
    glDeleteProgram(disk_program_);
}

void PrimitiveRenderer::draw(const std::vector<DiskInstance>& disks, const std::vector<SegmentInstance>& segments,
                             int width, int height, float clip_x0, float clip_y0, float clip_x1, float clip_y1) {
    glViewport(0, 0, width, height);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_SCISSOR_TEST);  // GL's origin is the bottom left
    glScissor(GLint(clip_x0), GLint(float(height) - clip_y1), GLsizei(clip_x1 - clip_x0), GLsizei(clip_y1 - clip_y0));
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, corner_buffer_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glVertexAttribDivisor(0, 0);

    if (!disks.empty()) {
        glUseProgram(disk_program_);
        glUniform2f(glGetUniformLocation(disk_program_, "viewport"), float(width), float(height));
        glEnableVertexAttribArray(1);
        glVertexAttribDivisor(1, 1);
        glEnableVertexAttribArray(2);
        glVertexAttribDivisor(2, 1);
        draw_in_batches(disk_buffer_, disks, [] {
            glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(DiskInstance), nullptr);
            glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(DiskInstance),
                                  reinterpret_cast<void*>(offsetof(DiskInstance, color)));
        });
        glDisableVertexAttribArray(1);
        glDisableVertexAttribArray(2);
    }
    if (!segments.empty()) {
        glUseProgram(segment_program_);
        glUniform2f(glGetUniformLocation(segment_program_, "viewport"), float(width), float(height));
        for (GLuint attribute = 1; attribute <= 3; ++attribute) {
            glEnableVertexAttribArray(attribute);
            glVertexAttribDivisor(attribute, 1);
        }
        draw_in_batches(segment_buffer_, segments, [] {
            glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(SegmentInstance), nullptr);
            glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(SegmentInstance),
                                  reinterpret_cast<void*>(offsetof(SegmentInstance, width)));
            glVertexAttribPointer(3, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(SegmentInstance),
                                  reinterpret_cast<void*>(offsetof(SegmentInstance, color)));
        });
        glDisableVertexAttribArray(1);
        glDisableVertexAttribArray(2);
        glDisableVertexAttribArray(3);
    }
    glDisableVertexAttribArray(0);
    glBindVertexArray(0);
    glUseProgram(0);
    glDisable(GL_SCISSOR_TEST);
}

}  // namespace rockdem::render
