// Runs into output folders: one preset (`rockdem run`), a grid of one preset's variants
// (`rockdem sweep`), shared by the study of several presets over one grid (study.h).
#pragma once

#include "render/plot.h"
#include "scenario.h"

#include "assembly_run.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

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

// One axis of a grid: a preset path and its values (JSON text; a bare word is a string).
struct SweepAxis {
    std::string path;
    std::vector<std::string> values;
    std::string origin = "--vary";  // where the values come from, for messages
};
SweepAxis parse_vary(const std::string& vary);  // PATH=V1,V2,…

struct SweepMember {
    std::string label;                // "b2=-8e8, b4=-5000"
    std::vector<std::string> values;  // one per axis
    Scenario scenario;
};

// Every point of the grid over `axes` (the last axis fastest), each validated before any work;
// a bad value is reported as coming from its axis. `changes` apply to every member first.
std::vector<SweepMember> sweep_members(const std::string& preset, const std::vector<SweepAxis>& axes,
                                       const std::vector<Assignment>& changes);

// Runs every member into folder/member_N/ and writes summary.csv, sweep.csv, family.png and
// report.html there; returns what each member measured. `starting` hears of each member first.
std::vector<RunSummary> run_sweep(const Scenario& base, const std::vector<SweepAxis>& axes,
                                      const std::vector<SweepMember>& members, const std::filesystem::path& folder, bool quiet,
                                      const std::function<void(std::size_t member)>& starting = {});

}  // namespace rockdem::workbench
