// Macro measures of a stress–strain curve (model.md §5): modulus by least squares over
// 10–40 % of peak, peak stress and strain, the sudden post-peak drop, the post-peak slope.
// Input is in the loading sense: strain and stress magnitudes, positive while loading.
#pragma once

#include <optional>
#include <vector>

namespace rockdem::sim {

struct CurveMetrics {
    double peak_stress = 0.0;       // Pa
    double strain_at_peak = 0.0;
    std::size_t peak_index = 0;
    std::optional<double> young_modulus;        // Pa, fit over 10–40 % of peak before it
    std::optional<double> drop_fraction;        // stress right after the sudden drop / peak
    std::optional<double> strain_after_drop;
    std::optional<double> post_peak_slope;      // Pa, fit over 80 %…30 % of peak after the drop
    double final_fraction = 0.0;                // last stress / peak
};

struct MetricsOptions {
    double fit_low = 0.10, fit_high = 0.40;     // modulus window, fractions of peak
    double sudden_drop = 0.05;                  // a one-step fall of this fraction of peak is "sudden"
    // 0: the drop level is the first point after the fall (exact quasi-static curves). > 0: the
    // median over the strain window of this × strain at peak after the fall, so the ringing of a
    // dynamic run after the snap is not taken for the level it settles to.
    double drop_settle = 0.0;
    double slope_high = 0.80, slope_low = 0.30; // post-peak slope window, fractions of peak
};

// Least-squares slope of y on x (with intercept); nullopt for fewer than two distinct x.
std::optional<double> least_squares_slope(const std::vector<double>& x, const std::vector<double>& y);

CurveMetrics measure_curve(const std::vector<double>& strain, const std::vector<double>& stress,
                           const MetricsOptions& options = {});

}  // namespace rockdem::sim
