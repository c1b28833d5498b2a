// Running a micromodel scenario: the two-disk test of each curve (one, or one per normal stress
// of a shear test), its measures, and the H(α) surface of a sensitivity family.
#pragma once

#include "workbench/run/run_summary.h"
#include "workbench/preset/scenario.h"
#include "sim/lab/curve_metrics.h"
#include "sim/lab/micromodel.h"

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

// What the run measured (run_summary.h).
RunSummary summarize(const Scenario& scenario, const MicroRun& run);
// H(α) of the loading branch over α and the family's parameters, interpolated linearly
// between its first and last member (41 parameter points × 101 α points).
struct SurfaceGrid {
    std::vector<std::string> paths;                // the overridden preset paths
    std::vector<std::vector<double>> parameters;   // per parameter point, one value per path
    std::vector<double> alpha;
    std::vector<double> h;                         // [parameter point × alpha.size() + alpha index], Pa
};
SurfaceGrid surface_grid(const Scenario& base, const Family& family, const std::vector<MicroRun>& runs);

}  // namespace rockdem::workbench
