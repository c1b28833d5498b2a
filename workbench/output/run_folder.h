// One preset run into an output folder, as `rockdem run` does: the run with its frames and
// progress, its files, its report. Sweeps, studies and the live workbench run their members so.
#pragma once

#include "workbench/preset/scenario.h"
#include "workbench/run/assembly_run.h"
#include "workbench/run/run_summary.h"
#include "render/plot.h"

#include <filesystem>

namespace rockdem::workbench {

// One run into `folder`: outputs, report, and the curve in the loading sense for a family plot;
// `control` checkpoints an assembly run, stops it when interrupted, or resumes it.
struct RunOutcome {
    RunSummary summary;  // what result.json holds, typed
    render::Series curve;
    render::Series other_branch;  // output.post_peak_branches: configuration 0 on the other branch
    bool interrupted = false;
};
RunOutcome run_into(const Scenario& scenario, const std::filesystem::path& folder, bool quiet, const RunControl& control = {});

}  // namespace rockdem::workbench
