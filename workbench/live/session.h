// The interactive session (`rockdem workbench`): one scenario driven by one command per
// line, from a terminal or a script. After each command it renders the workbench frame —
// ImGui panels (scenario and parameters, run controls, live metrics) beside the packing view
// and the live stress–strain curve — to a PNG in the frames folder and prints its path.
#pragma once

#include "workbench/run/assembly_run.h"
#include "render/canvas.h"
#include "render/packing_view.h"
#include "render/plot.h"

#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

// One line of the session's command set: `workbench --script` and `serve`'s console share it.
struct SessionCommand {
    enum class Verb { help, load, set, reset, step, run_strain, run_failure, pause, view, field, magnify, zoom, pan, snapshot, quit };
    Verb verb = Verb::help;
    std::string text;              // load: the preset; set: PATH=VALUE; view; field; snapshot: the file
    double value = 0, value2 = 0;  // step N, run strain S, magnify M, zoom F, pan DX DY (mm)
};
// None for a blank or comment line; a bad line throws std::runtime_error with its usage.
std::optional<SessionCommand> parse_session_command(const std::string& line);

// What the packing and curve views show: which of them, the zoom and pan (m) and the style.
struct RunView {
    std::string view = "workbench";  // workbench | packing | curve
    double zoom = 1.0, pan_x = 0.0, pan_y = 0.0;
    render::PackingStyle style;
};
struct RunViewLayout {
    ImVec2 packing_from, packing_to;  // where the packing was drawn, pixels
    double metres_per_pixel = 0.0;
};
// The packing and the live curve (with `levels`) right of x = `left`, as the session and
// `serve` draw them.
RunViewLayout draw_run_views(render::Canvas& canvas, ImDrawList* list, float left, const Scenario& scenario, const sim::Assembly& assembly,
                             std::vector<sim::MacroRow> rows, const sim::MacroRow& now, const RunView& view,
                             const std::vector<render::Level>& levels);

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

}  // namespace rockdem::workbench
