#include "sim/lab/curve_metrics.h"

#include <algorithm>
#include <cmath>

namespace rockdem::sim {

std::optional<double> least_squares_slope(const std::vector<double>& x, const std::vector<double>& y) {
    const std::size_t n = x.size();
    if (n < 2) return std::nullopt;
    double mx = 0.0, my = 0.0;
    for (std::size_t i = 0; i < n; ++i) { mx += x[i]; my += y[i]; }
    mx /= double(n);
    my /= double(n);
    double sxx = 0.0, sxy = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
    }
    if (sxx == 0.0) return std::nullopt;
    return sxy / sxx;
}

namespace {

// Points of the window [low, high] × peak on a monotone stretch of the curve.
std::optional<double> window_slope(const std::vector<double>& strain, const std::vector<double>& stress,
                                   std::size_t begin, std::size_t end, double low, double high) {
    std::vector<double> x, y;
    for (std::size_t i = begin; i < end; ++i) {
        if (stress[i] >= low && stress[i] <= high) {
            x.push_back(strain[i]);
            y.push_back(stress[i]);
        }
    }
    return least_squares_slope(x, y);
}

}  // namespace

CurveMetrics measure_curve(const std::vector<double>& strain, const std::vector<double>& stress,
                           const MetricsOptions& options) {
    CurveMetrics m;
    if (stress.empty()) return m;
    m.peak_index = std::size_t(std::max_element(stress.begin(), stress.end()) - stress.begin());
    m.peak_stress = stress[m.peak_index];
    m.strain_at_peak = strain[m.peak_index];
    m.final_fraction = m.peak_stress > 0.0 ? stress.back() / m.peak_stress : 0.0;
    if (m.peak_stress <= 0.0) return m;
    const double peak = m.peak_stress;

    m.young_modulus = window_slope(strain, stress, 0, m.peak_index + 1, options.fit_low * peak, options.fit_high * peak);

    // The sudden drop: the largest one-step fall right after the peak (within the steps
    // that keep falling), if it exceeds the threshold.
    std::size_t after = m.peak_index;
    double largest = 0.0;
    for (std::size_t i = m.peak_index + 1; i < stress.size() && stress[i] < stress[i - 1]; ++i) {
        const double fall = stress[i - 1] - stress[i];
        if (fall > largest) {
            largest = fall;
            after = i;
        }
    }
    std::size_t branch_start = m.peak_index;
    if (largest > options.sudden_drop * peak) {
        m.drop_fraction = stress[after] / peak;
        if (options.drop_settle > 0.0) {
            std::vector<double> window;
            const double end = strain[after] + options.drop_settle * m.strain_at_peak;
            for (std::size_t i = after; i < stress.size() && strain[i] <= end; ++i) window.push_back(stress[i]);
            std::nth_element(window.begin(), window.begin() + window.size() / 2, window.end());
            m.drop_fraction = window[window.size() / 2] / peak;
        }
        m.strain_after_drop = strain[after];
        branch_start = after;
    }

    // Post-peak slope on the descending branch that follows (stops where the curve turns up).
    std::size_t branch_end = branch_start + 1;
    while (branch_end < stress.size() && stress[branch_end] <= stress[branch_end - 1]) ++branch_end;
    m.post_peak_slope = window_slope(strain, stress, branch_start, branch_end, options.slope_low * peak,
                                     options.slope_high * peak);
    return m;
}

}  // namespace rockdem::sim
