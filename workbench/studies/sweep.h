// A grid of one preset's variants run into member folders (`rockdem sweep`), shared by the
// study of several presets over one grid (study.h); one run into a folder is run_folder.h.
#pragma once

#include "render/plot.h"
#include "workbench/preset/parameters.h"
#include "workbench/preset/scenario.h"

#include "workbench/output/run_folder.h"
#include "workbench/system/distribute.h"

#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace rockdem::workbench {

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
    std::exception_ptr refusal;       // its values make no valid preset (then `scenario` is empty)
};

// Every point of the grid over `axes` (the last axis fastest), each validated before any work;
// a bad value is reported as coming from its axis. A member with a bad value is kept with its
// refusal; when every member has one, the first is thrown. `changes` apply to every member first.
std::vector<SweepMember> sweep_members(const std::string& preset, const std::vector<SweepAxis>& axes,
                                       const std::vector<Assignment>& changes);
std::string refusal_reason(const SweepMember& member);  // empty without a refusal

struct MemberResult {
    RunSummary summary;
    std::string error;  // why the member failed (a bad value, a run that stopped); empty if it did not
};

// Runs every member into folder/member_N/ (as tasks: over the ranks of an MPI job, if any) and
// writes summary.csv, sweep.csv, family.png and report.html there, failed members with their
// reason; returns what each member measured. `starting` hears of each member as it starts;
// `appendix`, given what they measured, writes outputs of its own and returns the report's last section.
using SweepAppendix = std::function<std::string(const std::vector<MemberResult>&)>;
std::vector<MemberResult> run_sweep(const Scenario& base, const std::vector<SweepAxis>& axes,
                                    const std::vector<SweepMember>& members, const std::filesystem::path& folder, bool quiet,
                                    const std::function<void(std::size_t member)>& starting = {}, const SweepAppendix& appendix = {});

// The task "member": `scenario` run into `folder` as `rockdem run` does; its summary
// (summary_bytes) and curve back.
Task member_task(const Scenario& scenario, const std::filesystem::path& folder);
std::string run_member_task(const std::string& input, const std::filesystem::path& folder);
extern const TaskKind member_task_kind;

}  // namespace rockdem::workbench
