// Calibration, step 1 of issue 7: micromodel parameters fitted to a laboratory curve by least
// squares. A derivative-free simplex search copes with the sudden drop, where the misfit jumps
// as the drop passes the curve's points; the micromodel is cheap enough for thousands of runs.
#pragma once

#include "scenario.h"

#include <string>
#include <vector>

namespace rockdem::workbench {

struct CurvePoint {
    double strain = 0.0;  // tension positive
    double stress = 0.0;  // Pa
};

// A preset path the fit may move, within [lower, upper], from `start`.
struct FreeParameter {
    std::string path;
    double start = 0.0, lower = 0.0, upper = 0.0;
};

struct MicroFit {
    std::vector<double> values;          // per free parameter
    double rms_pct_of_peak = 0.0;        // RMS of (model − target) over the target's points, % of its peak
    std::vector<double> fitted_stress;   // the model at the target's strains, Pa
    int evaluations = 0;
    double wall_time_s = 0.0;
};

// A curve CSV with the header `strain,stress_pa` (tension positive), strains increasing;
// refused with the file, the line and what was expected.
std::vector<CurvePoint> read_curve_csv(const std::string& file);

// The micromodel's parameters on the regular square packing (model.md §7, exact): strengths,
// b1 and b3 × 2, b4 × ½, the rest × 1 (cohesion and cut-offs too, as in the paper's tables); the
// preset `micro` becomes Configuration O in the same test, explicit solver.
std::string square_packing_preset(const Scenario& micro);

// The misfit of `scenario` (a monotonic micromodel test) against `target`, as RMS % of the
// target's peak; the model's stress at the target's strains in `fitted` if given. A scenario
// the preset rules refuse gets an infinite misfit.
double micro_misfit(const Scenario& scenario, const std::vector<CurvePoint>& target, std::vector<double>* fitted = nullptr);

// Minimizes micro_misfit over the free parameters (Nelder–Mead on [0, 1]-scaled values, with
// restarts from the best point), starting from each parameter's `start`.
MicroFit fit_micromodel(const Scenario& base, const std::vector<CurvePoint>& target, const std::vector<FreeParameter>& free,
                        int max_evaluations = 4000);

}  // namespace rockdem::workbench
