// The interactive session (`rockdem workbench`): one scenario driven by one command per
// line, from a terminal or a script. After each command it renders the workbench frame —
// ImGui panels (scenario and parameters, run controls, live metrics) beside the packing view
// and the live stress–strain curve — to a PNG in the frames folder and prints its path.
#pragma once

#include "assembly_run.h"
#include "render/canvas.h"
#include "render/packing_view.h"

#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

class Session {
public:
    Session(std::filesystem::path frames, std::ostream& out, std::ostream& err);
    ~Session();

    // Runs one command line. False once the session should end (quit).
    bool execute(const std::string& line);
    int errors() const { return errors_; }
    const std::filesystem::path& last_frame() const { return last_frame_; }
    static const char* help_text();

private:
    void load(const std::string& file);
    void reset();
    void advance(std::int64_t steps, double to_strain, bool to_failure);
    render::Image render();
    void fail(const std::string& message);

    std::filesystem::path frames_;
    std::ostream& out_;
    std::ostream& err_;
    std::string file_;
    std::vector<std::string> overrides_;
    std::unique_ptr<Scenario> scenario_;
    std::unique_ptr<BuiltSpecimen> built_;
    std::unique_ptr<sim::UniaxialTest> test_;
    render::Canvas canvas_;
    render::PackingStyle style_;
    std::string view_ = "workbench";  // workbench | packing | curve
    double zoom_ = 1.0, pan_x_ = 0.0, pan_y_ = 0.0;  // pan in m
    bool paused_ = true;
    std::string status_ = "no scenario loaded: load PRESET.json";
    int frame_ = 0, line_ = 0, errors_ = 0;
    std::filesystem::path last_frame_;
};

struct WorkbenchOptions {
    std::string preset, script, frames = "out/workbench";
};
int workbench_command(const WorkbenchOptions& options);

}  // namespace rockdem::workbench
