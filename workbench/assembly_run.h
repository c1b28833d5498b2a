// Running a disk-assembly scenario (regular or irregular packing between grips) with the
// explicit solver, and writing its outputs (architecture.md, "Contracts").
#pragma once

#include "distribute.h"
#include "run_summary.h"
#include "scenario.h"
#include "sim/curve_metrics.h"
#include "sim/micromodel.h"
#include "sim/uniaxial_test.h"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

// How the bonds of an irregular packing differ from those of the lattice it perturbs.
struct BondChange {
    std::size_t lattice = 0;  // bonds the unperturbed lattice has with the same tolerance
    std::size_t lost = 0;     // of those, not bonded after the perturbation
    std::size_t gained = 0;   // bonded pairs that are not lattice bonds
};

struct BuiltSpecimen {
    sim::Assembly assembly;
    sim::SpecimenFrame frame;
    std::vector<std::int32_t> row;  // lattice row of each disk
    double porosity = 0.0;
    BondChange bonds;
    double disc_diameter = 0.0;  // brazilian: D, m
};

// The packing of `scenario` for configuration `index` (seed + index), bonded. An irregular
// packing whose perturbation makes two disks overlap by more than the mean radius is refused
// (PresetError on specimen.amplitude).
BuiltSpecimen build_specimen(const Scenario& scenario, int index);
// Builds every configuration's packing, so that one that cannot be built is refused before any run.
void check_packings(const Scenario& scenario);

struct AssemblyCurve {
    sim::UniaxialResult result;
    sim::CurveMetrics metrics;             // loading sense
    std::optional<double> poisson_ratio;   // −ε_lat/ε_axial over the modulus window
    double max_kinetic_ratio_to_peak = 0;  // from 10 % of peak up to the peak
    std::size_t disks = 0, contacts = 0, bonded = 0, frictional = 0;
    double coordination = 0.0, porosity = 0.0;
    BondChange bonds;
    std::int32_t first_crack_row = -1;     // the lower row of the first broken contact
    sim::Extent extent;                    // the specimen's at the start
    std::vector<std::int64_t> band_bonds;  // bonds at the start in each band of the crack statistics
    double disc_diameter = 0.0;            // brazilian: D, m
};


struct AssemblyRun {
    std::vector<AssemblyCurve> configurations;
    double wall_time_s = 0.0;
    // solver.compare: configuration 0 again with the other solver.
    std::vector<AssemblyCurve> comparison;
    double comparison_wall_time_s = 0.0;
    // output.post_peak_branches: configuration 0 on the other post-peak branch, and the
    // micromodel of the square packing's law taken back (post_peak.h).
    std::vector<AssemblyCurve> other_branch;
    std::vector<sim::MicroRow> micromodel;
    // Stopped early (Ctrl-C, kill, --stop-after-steps): the configurations so far, the last
    // one partial, and a checkpoint in `folder` to resume from.
    bool interrupted = false;
    std::string folder;
};

// Whether a packing test's curve peaked before test.max_strain (else its largest stress, at the
// end, is only a lower bound of the strength).
bool peaked_before_max_strain(const sim::CurveMetrics& metrics, const Scenario& scenario);

// Where and how a configuration cracked: the breaks by mode, their density in bands of the
// specimen's height (where it localized).
CrackStatistics crack_statistics(const AssemblyCurve& curve);
// cracks.csv: every break of every configuration.
std::string cracks_csv(const AssemblyRun& run);

// Sees configuration 0 as it runs: every recorded row with the assembly, then the final state;
// its own state goes into checkpoints and comes back from them.
struct RunObserver {
    std::function<void(const sim::MacroRow&, const sim::Assembly&)> record;
    std::function<void(sim::Assembly&)> finish;  // the final state, as it is on return
    std::function<std::string()> save;
    std::function<void(const std::string&)> restore;
};

struct AssemblyCheckpoint;

// Checkpoints and interrupts of a run (rockdem run --checkpoint-every, --stop-after-steps,
// Ctrl-C; rockdem resume).
struct RunControl {
    std::filesystem::path folder;       // the run's folder, for checkpoint.rdck (empty: neither checkpoints nor interrupts)
    std::int64_t checkpoint_every = 0;  // steps of a configuration's test (0: only when interrupted)
    std::int64_t stop_after_steps = 0;  // stop as if interrupted after this many steps of all configurations (0: never)
    const AssemblyCheckpoint* resume = nullptr;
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
std::string run_configuration_task(const std::string& input);

// The name of the solver `solver.compare` runs beside the preset's own.
std::string other_solver(const Scenario& scenario);

// Two runs of the same specimen (e.g. the explicit and the implicit solver), in the loading sense.
struct CurveComparison {
    double max_pre_peak_difference = 0.0;  // max |σ_other(ε) − σ_ref(ε)| over ref's rows up to its peak, / ref's peak
    std::size_t compared_rows = 0;
};
CurveComparison compare_curves(const AssemblyCurve& reference, const AssemblyCurve& other, double sign);

// y at `at` on the polyline (x ascending), linear between its points; none outside [x0, x_last).
std::optional<double> interpolate(const std::vector<double>& x, const std::vector<double>& y, double at);

std::string assembly_curve_csv(const AssemblyRun& run);
// What the run measured (run_summary.h), and result.json: that and the run's details.
RunSummary summarize(const Scenario& scenario, const AssemblyRun& run);
std::string assembly_result_json(const Scenario& scenario, const AssemblyRun& run, const RunSummary& summary);
// Writes curve.csv, curve.png, preset.json and result.json; returns what the run measured.
// A run that went non-finite is reported (throws) after what it recorded is written.
RunSummary write_assembly_outputs(const Scenario& scenario, const AssemblyRun& run, const std::filesystem::path& folder);

}  // namespace rockdem::workbench
