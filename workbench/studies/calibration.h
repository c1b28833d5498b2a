// Calibration, step 1 of issue 7: micromodel parameters fitted to a laboratory curve by least
// squares. A derivative-free simplex search copes with the sudden drop, where the misfit jumps
// as the drop passes the curve's points; the micromodel is cheap enough for thousands of runs.
// A law without a micromodel (the parallel bond: its bonds join disks of a packing) is fitted
// on its packing instead, a run per evaluation (issue 41).
#pragma once

#include "workbench/preset/curve_file.h"
#include "workbench/preset/scenario.h"
#include "sim/lab/curve_metrics.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

// A measure of the curve (a result.json key: young_modulus_pa, peak_stress_pa, strain_at_peak,
// post_peak_drop_fraction, final_stress_fraction) to hit, with its weight.
struct MetricTarget {
    std::string key;
    double value = 0.0, weight = 1.0;
    // "": of the base preset's test; "traction" or "compression": of the same material in that
    // test (a joint calibration fits both senses with one set of parameters).
    std::string test;
    std::string label() const { return test.empty() ? key : test + "." + key; }
};

// {"young_modulus_pa": 4.9e9, …, "weights": {"young_modulus_pa": 2, …}} (the keys of
// target_keys(), and a packing's poisson_ratio), or for a joint
// calibration {"traction": {…}, "compression": {…}}, each section of that form; refused with the
// file, the key and what was expected.
std::vector<MetricTarget> read_metric_targets(const std::string& file);

// The model a calibration fits: the preset's micromodel, or for a packing preset its first
// configuration's curve (the parallel bond has no micromodel; either law can be fitted on the
// packing it will run on).
struct ModelCurve {
    std::vector<CurvePoint> rows;  // strain, stress: tension positive
    sim::CurveMetrics metrics;     // in the loading sense
    std::optional<double> poisson_ratio;  // a packing's
};
// A metric target's key of the model's run (curve_metric's, and poisson_ratio); none where it has none.
std::optional<double> model_metric(const ModelCurve& model, const std::string& key);
bool fits_packing(const Scenario& scenario);  // the model is the packing, not a micromodel
ModelCurve run_model(const Scenario& scenario);
double preset_max_strain(const Scenario& scenario);  // its test's test.max_strain

// The base preset run as the micromodel `test` ("traction" or "compression") up to `max_strain`,
// in as many strain increments as the base's test has; a packing in `test`, to `max_strain` or
// its stop rule.
Scenario in_test(const Scenario& base, const std::string& test, double max_strain);


// A preset path the fit may move, within [lower, upper], from `start`.
struct FreeParameter {
    std::string path;
    double start = 0.0, lower = 0.0, upper = 0.0;
    bool bounds_given = false;  // by --free PATH=LOW:HIGH (else the data's start chose them)
};

// Each bound the data chose on which a fit ended (`values`, within 1e-3 of the span, as
// bound_warnings says) moved out by twice the span, within the parameter's range: a rock far
// from the base preset can lie beyond them. Returns what moved, one line each; bounds given with
// --free and bounds at the range stay.
std::vector<std::string> widen_ended_bounds(std::vector<FreeParameter>& free, const std::vector<double>& values);

// What the data say: E from the curve's initial slope (least squares over its rising part up to
// 40 % of the peak) and its peak; or the metrics' young_modulus_pa and peak_stress_pa.
struct DataStart {
    std::optional<double> modulus, peak;  // Pa, loading sense
    std::optional<double> other_peak;     // a joint calibration: the other sense's peak_stress_pa
};
DataStart start_from_data(const std::vector<CurvePoint>& target, const std::vector<MetricTarget>& metrics);

// The base preset's micromodel curve moved onto the data's modulus and peak — the fit's start,
// however far the rock is from the preset: with r = E_data/E_n and s = peak_data/(σ + H(0)) of
// the loaded branch, the moduli × r, the branch's σ, b1, b3 × s, b2 × r, b4 × r/s (its decay in
// the plastic strain, which scales as s/r), the cut-offs × s/r; the other branch's σ, b1, b3 ×
// its own s where the data give its peak (a joint calibration). What the data do not give stays.
// A packing preset's law (the parallel bond) is moved by its own run: r and s the data's
// modulus and peak over the packing's, every modulus × r and strength × s, which moves its curve
// σ(ε) onto s σ(ε r/s), the data's modulus and peak.
Scenario scaled_to_data(const Scenario& base, const DataStart& data);

// The paths a fit moves by default: E_n and the loaded branch's strength; its b1 and b4 when it
// has a hyperbolic part (b1 ≠ 0), its b2 when it has a linear one; the same of the other branch
// when `metrics` target the other sense too. Under the parallel bond: both moduli and the means
// of both strengths. The paper's law on a packing: E_n and σ_T, and the cohesion where
// compression is fitted (what fails first there is the inclined contacts' shear). Where the
// packing's poisson_ratio is a target, the shear stiffness too (E_t; the bond's k_n/k_s ratios).
std::vector<std::string> default_free_paths(const Scenario& base, const std::vector<MetricTarget>& metrics = {});

// The free parameters of `entries` (PATH, or PATH=LOW:HIGH; empty: default_free_paths), started
// at `start`'s values. Without bounds, E_n and the branch's strength (the parallel bond's moduli
// and strengths) may move a factor 3 either side of the start, a b4 a factor 10, the others a
// factor 2 (within the registry's range).
// Refused with the entry that is wrong.
std::vector<FreeParameter> free_parameters(const Scenario& start, const std::vector<std::string>& entries,
                                           const std::vector<MetricTarget>& metrics = {});

struct ModelFit {
    std::vector<double> values;          // per free parameter
    double rms_pct_of_peak = 0.0;        // RMS of (model − target) over the target's points, % of its peak (0: no curve)
    double objective = 0.0;              // √(curve RMS² + Σ weight × (100 relative metric error)²)
    std::vector<double> metric_values;   // the model's, per metric target
    std::vector<double> fitted_stress;   // the model at the target's strains, Pa, loading sense
    int evaluations = 0;
    bool budget_spent = false;           // the search ended on max_evaluations, not converged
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

// The misfit of `scenario` (its model's monotonic test, traction or compression): the RMS of
// its curve against `target` (in the loading sense) in % of the target's peak, combined with the weighted relative errors (in %) of
// `metrics`. The model's stress at the target's strains in `fitted`, its metrics in
// `metric_values`, the curve part alone in `curve_rms`, if given.
double model_misfit(const Scenario& scenario, const std::vector<CurvePoint>& target, std::vector<double>* fitted = nullptr,
                    const std::vector<MetricTarget>& metrics = {}, std::vector<double>* metric_values = nullptr,
                    double* curve_rms = nullptr);

// The derivative-free local searches compared on the round trips (calibration_test.cpp): our
// Nelder–Mead, NLopt's bounded BOBYQA (quadratic models) and Sbplx (Nelder–Mead on subspaces),
// and `all`: the three from the same start, the best kept (each alone stalls on one of the round
// trips' rocks, and none of the others escapes from where one stalled: the best of the three
// stalls on none).
enum class Optimizer : std::uint8_t { nelder_mead, bobyqa, sbplx, all };
const char* optimizer_name(Optimizer optimizer);
Optimizer optimizer_named(const std::string& name);  // one of the names optimizer_name gives

// Minimizes `objective` over [0, 1]ⁿ from `start`, restarted from the best point with a search
// half the size each time (0.2 of the box, down to 1e-4); returns the best point. `all` gives
// each of its searches `max_evaluations`.
struct UnitBoxMinimum {
    std::vector<double> point;
    bool budget_spent = false;  // a search stopped on max_evaluations before its smallest size
};
UnitBoxMinimum minimize_in_unit_box(const std::function<double(const std::vector<double>&)>& objective, std::vector<double> start,
                                    Optimizer optimizer, int max_evaluations, int& evaluations);

// Minimizes model_misfit over the free parameters (on [0, 1]-scaled values), starting from each
// parameter's `start`, with at most `max_evaluations` runs of the model per search. `target` or
// `metrics` may be empty (not both); the objective is the misfit above.
ModelFit fit_model(const Scenario& base, const std::vector<CurvePoint>& target, const std::vector<FreeParameter>& free,
                        const std::vector<MetricTarget>& metrics = {}, int max_evaluations = 4000, Optimizer optimizer = Optimizer::all);

// fit_model, and where it ends on a bound the data chose, that bound widened (widen_ended_bounds)
// and the fit gone on from where it stopped, four times at most: a rock far from the base preset
// can lie beyond the data's bounds. `free` ends with the bounds used; each widening is in
// `widened` and, as it happens, given to `note`.
struct WideningFit {
    ModelFit fit;
    std::vector<FreeParameter> free;
    std::vector<std::string> widened;
};
WideningFit fit_widening(const Scenario& start, const std::vector<CurvePoint>& target, std::vector<FreeParameter> free,
                         const std::vector<MetricTarget>& metrics, int max_evaluations, Optimizer optimizer,
                         const std::function<void(const std::string&)>& note = {});

// Where a fitted value sits on its bound (within 1e-3 of the range): a warning naming the
// parameter and the bound, else empty.
std::vector<std::string> bound_warnings(const std::vector<FreeParameter>& free, const std::vector<double>& values);
// A fit's warnings: its bounds (above), and a search stopped by its budget of `max_runs`.
std::vector<std::string> fit_warnings(const std::vector<FreeParameter>& free, const ModelFit& fit, int max_runs);

}  // namespace rockdem::workbench
