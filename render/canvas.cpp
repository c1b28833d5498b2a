#include "canvas.h"

#include "gl.h"

#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace rockdem::render {

std::string font_path() { return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"; }

namespace {
std::mutex& render_lock() {
    static std::mutex lock;
    return lock;
}
}  // namespace

Canvas::Canvas(int width, int height) : context_(width, height) {
    const std::lock_guard<std::mutex> lock(render_lock());
    // AddFontFromFileTTF aborts on a missing file: check first.
    if (!std::filesystem::exists(font_path()))
        throw std::runtime_error("font " + font_path() + " not found: apt-get install -y fonts-dejavu-core");
    IMGUI_CHECKVERSION();
    imgui_ = ImGui::CreateContext();
    ImGui::SetCurrentContext(imgui_);
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.LogFilename = nullptr;
    io.DisplaySize = ImVec2(float(width), float(height));
    io.DeltaTime = 1.0f / 60.0f;
    const float scale = float(height) / 960.0f;  // labels keep their size relative to the frame
    // Latin-1 plus the Greek letters, punctuation (‰, –, ·) and mathematical signs labels use.
    ImFontGlyphRangesBuilder builder;
    builder.AddRanges(io.Fonts->GetGlyphRangesDefault());
    static const ImWchar extra[] = {0x0370, 0x03FF, 0x2000, 0x206F, 0x2190, 0x21FF, 0x2200, 0x22FF, 0};
    builder.AddRanges(extra);
    builder.BuildRanges(&glyph_ranges_);
    fonts_.body = io.Fonts->AddFontFromFileTTF(font_path().c_str(), 17.0f * scale, nullptr, glyph_ranges_.Data);
    fonts_.title = io.Fonts->AddFontFromFileTTF(font_path().c_str(), 23.0f * scale, nullptr, glyph_ranges_.Data);
    if (!fonts_.body || !fonts_.title) throw std::runtime_error("cannot load " + font_path());
    io.FontDefault = fonts_.body;
    if (!ImGui_ImplOpenGL3_Init("#version 330 core")) throw std::runtime_error("ImGui's OpenGL3 backend failed to start");
    primitives_ = std::make_unique<PrimitiveRenderer>();
}

Canvas::~Canvas() {
    // A frame begun and not finished (an exception between) still holds the lock.
    const std::unique_lock<std::mutex> lock = frame_lock_.owns_lock() ? std::move(frame_lock_) : std::unique_lock<std::mutex>(render_lock());
    context_.make_current();
    primitives_.reset();
    ImGui::SetCurrentContext(imgui_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(imgui_);
}

ImDrawList* Canvas::begin() { return begin({}); }

ImDrawList* Canvas::begin(const std::function<void(ImGuiIO&)>& input) {
    frame_lock_ = std::unique_lock<std::mutex>(render_lock());
    context_.make_current();
    ImGui::SetCurrentContext(imgui_);
    if (input) input(ImGui::GetIO());
    disks.clear();
    segments.clear();
    clip = ImVec4(0, 0, float(width()), float(height()));
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    return ImGui::GetForegroundDrawList();
}

Image Canvas::finish(std::uint32_t background) {
    ImGui::Render();
    glViewport(0, 0, width(), height());
    const ImVec4 c = ImGui::ColorConvertU32ToFloat4(background);
    glClearColor(c.x, c.y, c.z, c.w);
    glClear(GL_COLOR_BUFFER_BIT);
    primitives_->draw(disks, segments, width(), height(), std::max(0.0f, clip.x), std::max(0.0f, clip.y),
                      std::min(float(width()), clip.z), std::min(float(height()), clip.w));
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    Image image = context_.read_pixels();
    frame_lock_.unlock();
    return image;
}

}  // namespace rockdem::render
