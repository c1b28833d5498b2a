// The pictures of a run: frames of the packing beside the live curve, key frames (initial,
// peak, final), the stress–strain plot, family plots and H(α, b) maps, the animation.
#pragma once

#include "workbench/run/assembly_run.h"
#include "workbench/run/micro_run.h"
#include "render/canvas.h"
#include "render/packing_view.h"
#include "render/plot.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace rockdem::workbench {

// Frames of an assembly run as it goes: every `every` steps a frame into folder/frames/ (and
// with output.vtk its VTK state into folder/vtk/), a copy of the state at the peak, and the
// animation (and vtk/run.pvd) at the end.
class FrameRecorder {
public:
    FrameRecorder(const Scenario& scenario, const std::filesystem::path& folder);
    ~FrameRecorder();

    // Called with every recorded row: renders when the row's step is a multiple of `every`.
    void record(const sim::MacroRow& row, const sim::Assembly& assembly);
    // Writes key_peak.png, key_final.png and animation.gif (with output.vtk also
    // vtk/key_*.vtp and vtk/run.pvd: every frame and the final state); key_initial.png (and
    // .vtp) were written with the first row. The peak's key frame is drawn from the peak's
    // state kept beside `final_state` (sim::ShownPacking).
    void finish(const sim::Assembly& final_state);
    // What it holds so far (rows, key states, frame count, the animation), for a checkpoint.
    std::string save() const;
    void restore(const std::string& saved);

private:
    render::Image frame(const sim::ShownPacking& packing, const sim::MacroRow& row);
    long long frame_every() const;  // steps between frames (≤ 0: none)
    void write_vtk(const std::string& name, const sim::ShownPacking& packing, const sim::MacroRow& row) const;
    // NAME.png and, with output.vtk, vtk/NAME.vtp of a key state; returns the picture.
    render::Image write_key(const std::string& name, const sim::ShownPacking& packing, const sim::MacroRow& row);

    const Scenario& scenario_;
    std::filesystem::path folder_;
    std::unique_ptr<render::Canvas> canvas_;
    std::vector<sim::MacroRow> rows_;
    std::unique_ptr<sim::ViewState> peak_;  // the peak row's state (the model is the run's)
    sim::MacroRow peak_row_;
    int written_ = 0;
    std::vector<std::int64_t> broken_by_step_;  // per contact: the first recorded step that saw it broken (−1: not yet)
    struct Gif;
    std::unique_ptr<Gif> gif_;
};

// Stress (MPa) against strain (‰) in the loading sense (× sign), for a plot.
// The axes of a scenario's stress–strain plots, in its loading sense.
std::string strain_axis_label(const Scenario& scenario);
std::string stress_axis_label(const Scenario& scenario);

render::Series curve_series(const std::vector<sim::MacroRow>& rows, double sign, const std::string& label, ImU32 color);

// A frame: the packing (left) beside the stress–strain curve so far and the state (right).
render::Image render_frame(render::Canvas& canvas, const Scenario& scenario, const sim::ShownPacking& packing,
                           const std::vector<sim::MacroRow>& rows, const sim::MacroRow& now,
                           const render::PackingStyle& style);

// curve.png of an assembly run (all configurations, the peak, the E fit, the target).
void write_assembly_plot(const Scenario& scenario, const AssemblyRun& run, const std::filesystem::path& folder);
// post_peak.png: both post-peak branches and the micromodel (output.post_peak_branches).
void write_post_peak_plot(const Scenario& scenario, const AssemblyRun& run, const std::filesystem::path& folder);
// cracks.png: the breaks by mode against strain, their density along the height, and the crack
// map coloured by when each contact broke (one configuration).
void write_cracks_plot(const Scenario& scenario, const AssemblyCurve& curve, const std::filesystem::path& file);
// curve.png of a micromodel run.
void write_micro_plots(const Scenario& scenario, const MicroRun& run, const std::filesystem::path& folder);
// family_<name>.png (the members' curves, paper figs. 5, 7, 8) and surface_<name>.png
// (H over α and the parameter, figs. 4, 6).
void write_family_plots(const Scenario& scenario, const Family& family, const std::vector<MicroRun>& runs,
                        const SurfaceGrid& grid, const std::filesystem::path& folder, const std::string& name);


// A series of `colour` (render::series_color's index).
render::Series series_of(const std::string& label, const std::vector<double>& x, const std::vector<double>& y, std::size_t colour,
                         float thickness = 2.0f, bool dashed = false);
// The panels side by side in one PNG.
void write_plots(const std::filesystem::path& file, const std::vector<render::PlotSpec>& panels, int width, int height);
}  // namespace rockdem::workbench
