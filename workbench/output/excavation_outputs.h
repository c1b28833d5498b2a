// The files of an excavation run: result.json (the installed stress against the specified, the
// stages, Kirsch against the packing, the damage), stages.csv, profile.csv (the radial lines),
// the pictures (key_installed.png, key_final.png, profile.png) and report.html.
#pragma once

#include "workbench/preset/scenario.h"
#include "workbench/run/excavation_run.h"
#include "render/canvas.h"

#include <filesystem>
#include <memory>
#include <string>

namespace rockdem::workbench {

// Draws key_NAME.png of the assembly as the run shows it (run_excavation_test's on_state).
class ExcavationPictures {
public:
    ExcavationPictures(const Scenario& scenario, const std::filesystem::path& folder);
    ~ExcavationPictures();
    void draw(const sim::Assembly& assembly, const std::string& name);

private:
    const Scenario& scenario_;
    std::filesystem::path folder_;
    std::unique_ptr<render::Canvas> canvas_;
};

std::string excavation_result_json(const Scenario& scenario, const ExcavationRun& run);
// result.json, stages.csv, profile.csv, profile.png and report.html into `folder`.
void write_excavation_outputs(const Scenario& scenario, const ExcavationRun& run, const std::filesystem::path& folder);

}  // namespace rockdem::workbench
