// Calibration, step 2 of issue 7: from the micromodel's parameters to a packing's contact
// parameters (paper §5, model.md §7). The square packing has an exact conversion; every other
// packing goes through the paper's numerical procedure: runs over several sizes L/R (and
// stiffness ratios E_t/E_n) fitted with y = A e^(−C x) + B, then the conversion those laws
// give, checked on the target size and corrected where the check misses (paper §7).
#pragma once

#include "workbench/preset/law_scaling.h"
#include "workbench/run/assembly_run.h"
#include "workbench/preset/scenario.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

// y = A e^(−C x) + B (paper eq. 13), least squares, with standard errors from the residuals
// (NaN with fewer than four points). `size_effect` is false where y does not move with x, or
// moves in no way the sizes resolve (the best decay length below half the smallest size or
// beyond ten times the largest), and then A = 0, B = the mean and C is undetermined (NaN).
struct ExponentialLaw {
    double a = 0.0, b = 0.0, c = 0.0;
    double a_error = 0.0, b_error = 0.0, c_error = 0.0;
    double rms = 0.0;  // of the residuals
    bool size_effect = false;
    double at(double x) const { return size_effect ? a * std::exp(-c * x) + b : b; }
};
ExponentialLaw fit_exponential_law(const std::vector<double>& x, const std::vector<double>& y);
nlohmann::json law_json(const ExponentialLaw& law);

// Configuration O of `kind` (square | hexagonal | irregular | random: 25 × 50, the micromodel's
// radius; irregular and random five configurations) carrying the micromodel's law with contact
// strains at failure kept (cut-offs × ½, the packing's contact length R̄ against the
// micromodel's 2R̄), loaded as the micromodel is (implicit solver on the square packing,
// explicit at 1/s on the others); then `changes`.
Scenario packing_template(const Scenario& micro, SpecimenKind kind, const std::vector<Assignment>& changes);

// The packing that reproduces the micromodel when its modulus is `modulus_factor` × and its
// strength `strength_factor` × those of the micromodel's law carried as in packing_template.
// Square packing: exactly 1 and ½ (model.md §7).
Scenario converted_preset(const Scenario& packing_template, double modulus_factor, double strength_factor, const std::string& description);

struct ScalingRun {
    int columns = 0;
    double size = 0.0;        // x = L/R
    double ratio = 0.0;       // E_t/E_n
    int configuration = 0;
    double modulus_factor = 0.0, strength_factor = 0.0;  // E and peak over the micromodel's
};

struct ScalingStudy {
    std::vector<ScalingRun> runs;
    ExponentialLaw modulus, strength;          // Φ_E(x), Φ_t(x) at the preset's E_t/E_n
    std::vector<double> ratios;                // E_t/E_n of the stiffness study, the preset's first
    std::vector<ExponentialLaw> modulus_by_ratio;
    double target_size = 0.0;                  // x of the packing to convert to
    double wall_time_s = 0.0;
};

// The runs of the paper's procedure: the template at five sizes up to its own (rows in
// proportion) and four stiffness ratios (the preset's, 0.25, 0.5, 1), every configuration at
// the preset's ratio and the first at the others; each run to just past its peak.
// `micro_modulus`, `micro_peak`: the micromodel's, which the factors are measured against.
ScalingStudy run_scaling_study(const Scenario& packing_template, double micro_modulus, double micro_peak);
nlohmann::json scaling_json(const ScalingStudy& study);


// One packing preset and its run, every configuration.
struct PackingStage {
    Scenario preset;
    AssemblyRun run;
    Statistics modulus, peak;  // Pa, over the configurations
};

// Steps 2 and 3 on one packing. The square packing: the exact conversion and its run. Any
// other: the scaling study, the conversion its laws give at the target size, that run, and
// while its mean E or peak misses the micromodel's by more than 0.5 % the homogeneous
// correction (stiffness × E_micro/E, strengths × peak_micro/peak) and its run, at most three.
struct PackingCalibration {
    SpecimenKind kind = SpecimenKind::square;
    std::optional<ScalingStudy> study;
    double modulus_factor = 1.0, strength_factor = 0.5;  // Φ_E, Φ_t the conversion used
    PackingStage converted;
    std::optional<PackingStage> corrected;  // the last correction's
    int corrections = 0;
    // The final mean E and peak within 0.5 % of the micromodel's. Not so when the packing's
    // failure does not scale with its contact law (buckling, friction): then say so.
    bool converged = true;
    double micro_modulus = 0.0, micro_peak = 0.0;
    // The final E_n against the square packing's (the micromodel's own E_n): paper §7's ≈ −20 %.
    double stiffness_change_vs_square = 0.0;
    double wall_time_s = 0.0;
    const PackingStage& final_stage() const { return corrected ? *corrected : converted; }
};
PackingCalibration calibrate_packing(const Scenario& micro, SpecimenKind kind, const std::vector<Assignment>& changes,
                                     double micro_modulus, double micro_peak);
nlohmann::json packing_json(const PackingCalibration& c);

// scaling.png: Φ_E and Φ_t over L/R, the runs, the fitted laws and the paper's modulus law
// under both readings of x.
void write_scaling_plot(const std::filesystem::path& file, const ScalingStudy& study, int width, int height);

}  // namespace rockdem::workbench
