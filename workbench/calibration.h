// Calibration, step 1 of issue 7: micromodel parameters fitted to a laboratory curve by least
// squares. A derivative-free simplex search copes with the sudden drop, where the misfit jumps
// as the drop passes the curve's points; the micromodel is cheap enough for thousands of runs.
#pragma once

#include "curve_file.h"
#include "scenario.h"
#include "sim/curve_metrics.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

// A measure of the curve (a result.json key: young_modulus_pa, peak_stress_pa, strain_at_peak,
// post_peak_drop_fraction, final_stress_fraction) to hit, with its weight.
struct MetricTarget {
    std::string key;
    double value = 0.0, weight = 1.0;
};

// {"young_modulus_pa": 4.9e9, …, "weights": {"young_modulus_pa": 2, …}}; refused with the file,
// the key and what was expected.
std::vector<MetricTarget> read_metric_targets(const std::string& file);


// A preset path the fit may move, within [lower, upper], from `start`.
struct FreeParameter {
    std::string path;
    double start = 0.0, lower = 0.0, upper = 0.0;
};

struct MicroFit {
    std::vector<double> values;          // per free parameter
    double rms_pct_of_peak = 0.0;        // RMS of (model − target) over the target's points, % of its peak (0: no curve)
    double objective = 0.0;              // √(curve RMS² + Σ weight × (100 relative metric error)²)
    std::vector<double> metric_values;   // the model's, per metric target
    std::vector<double> fitted_stress;   // the model at the target's strains, Pa, loading sense
    int evaluations = 0;
    double wall_time_s = 0.0;
};

// The stress of `rows` (anything with .strain and .stress, tension positive) at each of the
// target's strains, both in the loading sense (× `sign`: +1 traction, −1 compression), by
// linear interpolation, held at the ends; the rows' loading-sense strains mostly increase.
template <class Row>
std::vector<double> stress_at_strains(const std::vector<Row>& rows, const std::vector<CurvePoint>& target, double sign = 1.0) {
    std::vector<double> out;
    if (rows.size() < 2) return out;
    std::size_t k = 1;
    for (const CurvePoint& p : target) {
        while (k + 1 < rows.size() && sign * rows[k].strain < p.strain) ++k;
        const double ea = sign * rows[k - 1].strain, eb = sign * rows[k].strain;
        const double w = eb > ea ? std::clamp((p.strain - ea) / (eb - ea), 0.0, 1.0) : 1.0;
        out.push_back(sign * (rows[k - 1].stress + w * (rows[k].stress - rows[k - 1].stress)));
    }
    return out;
}

// The curve × `sign`: tension-positive to the loading sense and back.
inline std::vector<CurvePoint> signed_curve(std::vector<CurvePoint> curve, double sign) {
    for (CurvePoint& p : curve) {
        p.strain *= sign;
        p.stress *= sign;
    }
    return curve;
}

// RMS of (model − target) in % of the target's peak magnitude.
double rms_pct_of_peak(const std::vector<double>& model, const std::vector<CurvePoint>& target);

// The misfit of `scenario` (a monotonic micromodel test, traction or compression): the RMS of
// its curve against `target` (in the loading sense) in % of the target's peak, combined with the weighted relative errors (in %) of
// `metrics`. The model's stress at the target's strains in `fitted`, its metrics in
// `metric_values`, the curve part alone in `curve_rms`, if given.
double micro_misfit(const Scenario& scenario, const std::vector<CurvePoint>& target, std::vector<double>* fitted = nullptr,
                    const std::vector<MetricTarget>& metrics = {}, std::vector<double>* metric_values = nullptr,
                    double* curve_rms = nullptr);

// Minimizes micro_misfit over the free parameters (Nelder–Mead on [0, 1]-scaled values, with
// restarts from the best point), starting from each parameter's `start`.
// `target` or `metrics` may be empty (not both); the objective is the misfit above.
MicroFit fit_micromodel(const Scenario& base, const std::vector<CurvePoint>& target, const std::vector<FreeParameter>& free,
                        const std::vector<MetricTarget>& metrics = {}, int max_evaluations = 4000);

}  // namespace rockdem::workbench
