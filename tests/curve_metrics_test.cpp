// Macro measures of a stress–strain curve (sim/lab/curve_metrics.h), on curves built of straight
// pieces whose modulus, peak, drop and post-peak slope are known exactly.
#include "sim/lab/curve_metrics.h"

#include <doctest/doctest.h>

#include <vector>

using namespace rockdem::sim;

namespace {

struct Curve {
    std::vector<double> strain, stress;
    void add(double e, double s) {
        strain.push_back(e);
        stress.push_back(s);
    }
};

// Linear to a peak of 10 MPa at 1e-3 (E = 10 GPa, steps of 1e-5), then what `after` adds.
template <class F>
Curve linear_then(F after) {
    Curve c;
    for (int i = 0; i <= 100; ++i) c.add(i * 1e-5, 10e9 * (i * 1e-5));
    after(c);
    return c;
}

}  // namespace

TEST_SUITE_BEGIN("unit");

// The slope with intercept, by hand: (0,0), (1,2), (2,1) has Sxy/Sxx = 1/2; fewer than two distinct x has none.
TEST_CASE("least_squares_slope") {
    CHECK(least_squares_slope({0.0, 1.0, 2.0}, {0.0, 2.0, 1.0}).value() == doctest::Approx(0.5));
    CHECK(least_squares_slope({1.0, 2.0, 4.0}, {5.0, 8.0, 14.0}).value() == doctest::Approx(3.0));
    CHECK_FALSE(least_squares_slope({1.0}, {1.0}).has_value());
    CHECK_FALSE(least_squares_slope({2.0, 2.0}, {1.0, 3.0}).has_value());
}

// Linear rise (E = 10 GPa), sudden fall to 60 %, softening of −20 GPa to 10 %, then a turn up the slope must leave out.
TEST_CASE("modulus, peak, sudden drop and post-peak slope of a piecewise-linear curve") {
    const Curve c = linear_then([](Curve& c) {
        const double peak = c.stress.back();
        for (int k = 0; k <= 25; ++k) c.add((101 + k) * 1e-5, 0.6 * peak - 20e9 * (k * 1e-5));
        c.add(127e-5, 0.5 * peak);
        c.add(128e-5, 0.5 * peak);
    });
    const CurveMetrics m = measure_curve(c.strain, c.stress);
    CHECK(m.peak_index == 100);
    CHECK(m.peak_stress == doctest::Approx(10e6));
    CHECK(m.strain_at_peak == doctest::Approx(1e-3));
    CHECK(m.young_modulus.value() == doctest::Approx(10e9).epsilon(1e-9));
    CHECK(m.drop_fraction.value() == doctest::Approx(0.6));
    CHECK(m.strain_after_drop.value() == doctest::Approx(101e-5));
    CHECK(m.post_peak_slope.value() == doctest::Approx(-20e9).epsilon(1e-9));
    CHECK(m.final_fraction == doctest::Approx(0.5));
}

// Falls of 2 % of peak: no sudden drop at the default 5 %, one at 1 %; a fit window of 0.7–0.95 takes a bilinear rise's upper leg.
TEST_CASE("the options set the drop threshold and the fit windows") {
    Curve c;
    for (int i = 0; i <= 50; ++i) c.add(i * 1e-5, 2e10 * (i * 1e-5));                // to 10 MPa, E = 20 GPa
    for (int i = 1; i < 50; ++i) c.add((50 + i) * 1e-5, 10e6 + 1e10 * (i * 1e-5));  // E = 10 GPa
    const double peak = 15e6;  // exact, as the falls of 0.3 MPa after it: the first is the largest
    c.add(100e-5, peak);
    for (int k = 1; k <= 40; ++k) c.add((100 + k) * 1e-5, peak - k * 0.3e6);
    const CurveMetrics plain = measure_curve(c.strain, c.stress);
    CHECK(plain.young_modulus.value() == doctest::Approx(2e10).epsilon(1e-9));
    CHECK_FALSE(plain.drop_fraction.has_value());
    CHECK_FALSE(plain.strain_after_drop.has_value());
    CHECK(plain.post_peak_slope.value() == doctest::Approx(-0.02 * peak / 1e-5).epsilon(1e-9));
    MetricsOptions options;
    options.fit_low = 0.7;
    options.fit_high = 0.95;
    options.sudden_drop = 0.01;
    const CurveMetrics tuned = measure_curve(c.strain, c.stress, options);
    CHECK(tuned.young_modulus.value() == doctest::Approx(1e10).epsilon(1e-9));
    CHECK(tuned.drop_fraction.value() == doctest::Approx(0.98));
    CHECK(tuned.strain_after_drop.value() == doctest::Approx(101e-5));
}

// Ringing after a snap: drop_settle takes the median over 0.65 × the peak strain after the fall, not the first point.
TEST_CASE("drop_settle: the drop level is the median of the ringing after the fall") {
    Curve c;
    for (int i = 0; i <= 10; ++i) c.add(i * 1e-4, i / 10.0);  // peak 1 at 1e-3
    for (double s : {0.4, 0.8, 0.45, 0.75, 0.5, 0.7, 0.6, 0.1, 0.1}) c.add(double(c.strain.size()) * 1e-4, s);
    CHECK(measure_curve(c.strain, c.stress).drop_fraction.value() == doctest::Approx(0.4));
    MetricsOptions settle;
    settle.drop_settle = 0.65;  // window 1.1e-3 … 1.75e-3: 0.4 0.8 0.45 0.75 0.5 0.7 0.6, median 0.6
    const CurveMetrics m = measure_curve(c.strain, c.stress, settle);
    CHECK(m.drop_fraction.value() == doctest::Approx(0.6));
    CHECK(m.strain_after_drop.value() == doctest::Approx(1.1e-3));
    CHECK(m.young_modulus.value() == doctest::Approx(1000.0));
}

// No positive stress, no measures: an empty curve and one that never loads leave every optional empty.
TEST_CASE("curves without a positive peak give no modulus, drop or slope") {
    const CurveMetrics empty = measure_curve({}, {});
    CHECK(empty.peak_stress == 0.0);
    CHECK_FALSE(empty.young_modulus.has_value());
    const CurveMetrics unloaded = measure_curve({0.0, 1e-4, 2e-4}, {0.0, -1.0, -2.0});
    CHECK(unloaded.peak_index == 0);
    CHECK_FALSE(unloaded.young_modulus.has_value());
    CHECK_FALSE(unloaded.post_peak_slope.has_value());
    CHECK(unloaded.final_fraction == 0.0);
}

TEST_SUITE_END();
