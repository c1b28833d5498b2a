// Running a packing preset: every configuration's test stepped to its end, with checkpoints
// and interrupts between steps, or handed out as tasks over the ranks of an MPI job; then the
// runs that follow them (solver.compare, output.post_peak_branches). What it returns is typed
// (assembly_curve.h); files are the output room's.
#pragma once

#include "workbench/run/assembly_curve.h"
#include "workbench/preset/scenario.h"
#include "workbench/system/distribute.h"
#include "sim/lab/uniaxial_test.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace rockdem::workbench {

// Sees configuration 0 as it runs: every recorded row with the assembly, then the final state;
// its own state goes into checkpoints and comes back from them.
struct RunObserver {
    std::function<void(const sim::MacroRow&, const sim::Assembly&)> record;
    std::function<void(const sim::Assembly&)> finish;  // the final state
    std::function<std::string()> save;
    std::function<void(const std::string&)> restore;
};

struct AssemblyCheckpoint;

// Checkpoints and interrupts of a run (rockdem run --checkpoint-every, --stop-after-steps,
// Ctrl-C; rockdem resume), and who else hears of its rows.
struct RunControl {
    std::filesystem::path folder;       // the run's folder, for checkpoint.rdck (empty: neither checkpoints nor interrupts)
    std::int64_t checkpoint_every = 0;  // steps of a configuration's test (0: only when interrupted)
    std::int64_t stop_after_steps = 0;  // stop as if interrupted after this many steps of all configurations (0: never)
    const AssemblyCheckpoint* resume = nullptr;
    std::function<void(const sim::MacroRow&)> on_row;  // configuration 0's recorded rows as they come (Python's progress)
};

// Every configuration of `scenario`, then the runs that follow them (solver.compare,
// output.post_peak_branches). With checkpoints (a folder in `control`, on one process) in
// order here; otherwise as tasks (distribute.h), spread over the ranks of an MPI job.
AssemblyRun run_assembly(const Scenario& scenario, const RunObserver& observer = {}, const RunControl& control = {});
// Every configuration of every scenario as one list of tasks (no comparison, no branches).
std::vector<AssemblyRun> run_assemblies(const std::vector<Scenario>& scenarios);
// The task "configuration": configuration `index` of `scenario` by its solver (or the other
// one); the curve back (write_curve), without its measures.
Task configuration_task(const Scenario& scenario, int index, bool other_solver);
extern const TaskKind configuration_task_kind;

}  // namespace rockdem::workbench
