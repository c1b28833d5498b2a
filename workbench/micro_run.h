// Running a micromodel scenario and writing its outputs (architecture.md, "Contracts").
#pragma once

#include "run_summary.h"
#include "scenario.h"
#include "sim/curve_metrics.h"
#include "sim/micromodel.h"

#include <filesystem>
#include <string>
#include <vector>

namespace rockdem::workbench {

struct MicroCurve {
    double normal_stress = 0.0;  // p of a shear curve, Pa
    std::vector<sim::MicroRow> rows;
    sim::CurveMetrics metrics;   // in the loading sense (magnitudes)
};

struct MicroRun {
    std::vector<MicroCurve> curves;  // one, or one per p for a shear test
    double wall_time_s = 0.0;
    std::int64_t steps = 0;
};

MicroRun run_micro(const Scenario& scenario);

// Curve rows as CSV (the `curve.csv` contract), keeping every `record_every`-th row plus
// the peak, every row with an event and the last row of each curve.
std::string micro_curve_csv(const Scenario& scenario, const MicroRun& run);

// What the run measured (run_summary.h); result.json: that, each curve's details, provenance
// and the preset that ran.
RunSummary summarize(const Scenario& scenario, const MicroRun& run);
std::string micro_result_json(const Scenario& scenario, const MicroRun& run, const RunSummary& summary);

// H(α) of the loading branch over α and the family's parameters, interpolated linearly
// between its first and last member (41 parameter points × 101 α points).
struct SurfaceGrid {
    std::vector<std::string> paths;                // the overridden preset paths
    std::vector<std::vector<double>> parameters;   // per parameter point, one value per path
    std::vector<double> alpha;
    std::vector<double> h;                         // [parameter point × alpha.size() + alpha index], Pa
};
SurfaceGrid surface_grid(const Scenario& base, const Family& family, const std::vector<MicroRun>& runs);

// Writes curve.csv, result.json, preset.json, the plots and key frames and, for sensitivity
// families, family_<name>.{csv,png} (a stress column per member) and surface_<name>.{csv,png}
// (H over α and the family's parameter) each. Returns what the run measured.
RunSummary write_micro_outputs(const Scenario& scenario, const MicroRun& run, const std::filesystem::path& folder);

}  // namespace rockdem::workbench
