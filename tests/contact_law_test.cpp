#include "sim/law/contact_law.h"

#include "sim_params.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace rockdem::sim;
using rockdem::test::akiyoshi;
using rockdem::test::kimachi;
using rockdem::test::tako;

namespace {

constexpr double length = 1e-3;  // ℓ of the micromodel, m

double residual(double modulus, const PlasticFunction& h, double limit, double trial, double alpha, double dg) {
    return trial - modulus * dg - std::max(0.0, limit + plastic_function(h, alpha + dg));
}

// Plain Newton from Δγ = 0, as a textbook return mapping would do it.
double plain_newton(double modulus, const PlasticFunction& h, double limit, double trial, double alpha) {
    double x = 0.0;
    for (int i = 0; i < 50; ++i) {
        const double r = residual(modulus, h, limit, trial, alpha, x);
        const double d = -modulus - plastic_function_slope(h, alpha + x);
        x -= r / d;
    }
    return x;
}

void check_consistent(const ContactParams& p, const ContactState& s) {
    // σ = E (ε − ε^p) holds in every bonded state.
    CHECK(s.normal_stress == doctest::Approx(p.normal_modulus * (s.normal_strain - s.normal_plastic_strain)).epsilon(1e-9).scale(1.0));
    CHECK(s.tangential_stress ==
          doctest::Approx(p.tangential_modulus * (s.tangential_strain - s.tangential_plastic_strain)).epsilon(1e-9).scale(1.0));
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("plastic function and its slope match the formula and a finite difference") {
    for (const ContactParams& p : {kimachi(), tako(), akiyoshi()}) {
        const PlasticFunction& h = p.tension;
        CHECK(plastic_function(h, 0.0) == doctest::Approx(h.b1 * std::pow(h.b5, h.b4) + h.b3).scale(1.0));
        for (double a : {0.0, 1e-5, 2e-4, 1e-3}) {
            const double da = 1e-9;
            const double fd = (plastic_function(h, a + da) - plastic_function(h, std::max(0.0, a - da))) / (a > 0 ? 2 * da : da);
            CHECK(plastic_function_slope(h, a) == doctest::Approx(fd).epsilon(a > 0 ? 1e-5 : 1e-4));
        }
    }
    // b4 = 0: the power term is the constant b1.
    const PlasticFunction flat{2.0, 3.0, -2.0, 0.0, 0.0};
    CHECK(plastic_function(flat, 0.5) == doctest::Approx(1.5));
    CHECK(plastic_function_slope(flat, 0.0) == 3.0);
}

TEST_CASE("return mapping: consistency |sigma| = Y(alpha) after every plastic step – to 1e-9") {
    std::mt19937_64 random(12345);
    std::uniform_real_distribution<double> normal_step(-2e-5, 4e-5);
    std::uniform_real_distribution<double> shear_step(-2e-5, 4e-5);
    int plastic_steps = 0;
    for (const ContactParams& p : {kimachi(), tako(), akiyoshi()}) {
        ContactState s;
        for (int k = 0; k < 4000 && is_bonded(s.mode); ++k) {
            const ContactUpdate u = update_contact(p, length, s, normal_step(random), shear_step(random));
            const bool plastic_tension = u.state.alpha_tension != s.alpha_tension;
            const bool plastic_compression = u.state.alpha_compression != s.alpha_compression;
            const bool plastic_shear = u.state.tangential_plastic_strain != s.tangential_plastic_strain;
            s = u.state;
            if (!is_bonded(s.mode)) break;
            check_consistent(p, s);
            if (plastic_tension || plastic_compression) {
                ++plastic_steps;
                const double y = plastic_tension ? tension_yield(p, s.alpha_tension) : compression_yield(p, s.alpha_compression);
                CHECK(std::abs(s.normal_stress) == doctest::Approx(y).epsilon(1e-9).scale(y == 0.0 ? 1e-9 : 0.0));
            }
            if (plastic_shear) {
                ++plastic_steps;
                const double y = shear_yield(p, s.alpha_shear, s.normal_stress);
                CHECK(std::abs(s.tangential_stress) == doctest::Approx(y).epsilon(1e-9).scale(y == 0.0 ? 1e-9 : 0.0));
            }
        }
    }
    CHECK(plastic_steps > 100);  // the walk really exercised the plastic branches
}

TEST_CASE("return mapping finds the smallest positive root when E + H' < 0 – where plain Newton fails") {
    const ContactParams p = kimachi();
    const double e = p.normal_modulus;
    REQUIRE(e + plastic_function_slope(p.tension, 0.0) < 0.0);  // the snap case of model.md §3
    const double trial = p.tension_strength * 1.001;
    const ReturnMapping rm = return_map(e, p.tension, p.tension_strength, trial, 0.0);
    CHECK(rm.plastic_multiplier > 0.0);
    CHECK(std::abs(residual(e, p.tension, p.tension_strength, trial, 0.0, rm.plastic_multiplier)) < 1e-9 * trial);
    // No root before it: the residual stays positive on a dense grid of (0, Δγ).
    for (int i = 1; i < 10000; ++i)
        REQUIRE(residual(e, p.tension, p.tension_strength, trial, 0.0, rm.plastic_multiplier * i / 10000.0) > 0.0);
    // The stress drops to ≈20 % of the peak (the paper's sudden drop).
    CHECK((trial - e * rm.plastic_multiplier) / p.tension_strength == doctest::Approx(0.195).epsilon(0.02));
    // Plain Newton from Δγ = 0 goes the wrong way (r' > 0 there) and ends on no valid root.
    const double newton = plain_newton(e, p.tension, p.tension_strength, trial, 0.0);
    const bool newton_valid = std::isfinite(newton) && newton > 0.0 &&
                              std::abs(residual(e, p.tension, p.tension_strength, trial, 0.0, newton)) < 1e-6 * trial;
    CHECK_FALSE(newton_valid);
}

TEST_CASE("return mapping on the zero floor: Δγ = trial/E exactly, whether the strength softened to zero before the step or within it") {
    // Linear softening of a 1 MPa cohesion at −2.94 GPa (the Kimachi shear law): Y = 0 from α = 3.4e-4 on.
    const PlasticFunction h{0.0, -2.94e9, 0.0, 1.0, 0.0};
    const double e = 1.8e9, limit = 1e6, trial = 0.3e6;
    for (const double alpha : {1e-3, 3.3e-4}) {  // on the floor already; 1e6 − 2.94e9 × 3.3e-4 = 29.8 kPa above it
        CAPTURE(alpha);
        const ReturnMapping rm = return_map(e, h, limit, trial, alpha);
        CHECK(rm.floored);
        CHECK(rm.plastic_multiplier == trial / e);
        CHECK(rm.yield_strength == 0.0);
        CHECK(rm.hardening_slope == 0.0);
        CHECK_FALSE(rm.unstable);
        CHECK(rm.plastic_value == plastic_function(h, alpha + trial / e));
        CHECK(rm.start_slope == (alpha > 1e6 / 2.94e9 ? 0.0 : h.b2));
    }
}

TEST_CASE("return mapping takes the first root when the residual has several (non-concave H)") {
    // Saturating hardening, then steep linear softening: r has a root near 0 and more later.
    const PlasticFunction h{-5e6, -3e9, 5e6, -1000.0, 1.0};
    const double e = 1e9, limit = 20e6, trial = limit * 1.01;
    const ReturnMapping rm = return_map(e, h, limit, trial, 0.0);
    CHECK(std::abs(residual(e, h, limit, trial, 0.0, rm.plastic_multiplier)) < 1e-9 * trial);
    for (int i = 1; i < 10000; ++i) REQUIRE(residual(e, h, limit, trial, 0.0, rm.plastic_multiplier * i / 10000.0) > 0.0);
    CHECK(residual(e, h, limit, trial, 0.0, 4e-3) > 0.0);  // a later positive stretch exists: several roots
    CHECK(rm.plastic_multiplier < 1e-4);
}

TEST_CASE("algorithmic tangent: E H'/(E + H') matches a finite difference – the snap is flagged unstable") {
    const ContactParams p = rockdem::test::akiyoshi();
    // Past the compression peak on the linear softening branch (E + b2 > 0).
    ContactState s;
    s = update_contact(p, length, s, -7.5e-3, 0.0).state;
    const ContactUpdate u = update_contact(p, length, s, -1e-6, 0.0);
    const double e = p.normal_modulus, b2 = p.compression.b2;
    CHECK_FALSE(u.unstable);
    CHECK(u.tangent.nn == doctest::Approx(e * b2 / (e + b2)).epsilon(1e-9));
    const double h = 1e-9;
    const double fd = (update_contact(p, length, u.state, -h, 0.0).state.normal_stress - u.state.normal_stress) / -h;
    CHECK(u.tangent.nn == doctest::Approx(fd).epsilon(1e-5));

    // Kimachi at its tensile peak: the step that crosses it snaps and is flagged.
    const ContactParams k = kimachi();
    ContactState peak;
    peak = update_contact(k, length, peak, k.tension_strength / k.normal_modulus, 0.0).state;
    const ContactUpdate snap = update_contact(k, length, peak, 1e-7, 0.0);
    CHECK(snap.unstable);
    CHECK((snap.events & event_sudden_drop) != 0);
    CHECK((snap.events & event_yield_tension) != 0);
}

TEST_CASE("shear tangent: d sigma_t / d eps_n from the pressure dependence of n(p) matches a finite difference") {
    ContactParams p = kimachi();
    p.shear = {0.0, 2e8, 0.0, 1.0, 0.0};  // hardening shear, so the plastic state is smooth
    ContactState s;
    s = update_contact(p, length, s, -2e6 / p.normal_modulus, 0.0).state;  // p = 2 MPa
    s = update_contact(p, length, s, 0.0, 1.3e-3).state;                  // past shear yield
    const ContactUpdate u = update_contact(p, length, s, 0.0, 1e-6);
    REQUIRE(u.state.alpha_shear > s.alpha_shear);
    const double h = 1e-9;
    const double fd_t = (update_contact(p, length, s, 0.0, 1e-6 + h).state.tangential_stress - u.state.tangential_stress) / h;
    const double fd_n = (update_contact(p, length, s, h, 1e-6).state.tangential_stress - u.state.tangential_stress) / h;
    CHECK(u.tangent.tt == doctest::Approx(fd_t).epsilon(1e-5));
    CHECK(u.tangent.tn == doctest::Approx(fd_n).epsilon(1e-5));
}

TEST_CASE("cut-offs: traction and tangential breaks – then a unilateral Coulomb contact") {
    const ContactParams p = tako();
    const double crit_n = p.normal_cutoff / length;
    ContactState s;
    s = update_contact(p, length, s, crit_n * 0.999, 0.0).state;
    CHECK(is_bonded(s.mode));
    ContactUpdate u = update_contact(p, length, s, crit_n * 0.002, 0.0);
    CHECK(u.state.mode == ContactMode::broken_tension);
    CHECK((u.events & event_broken_tension) != 0);
    CHECK(u.state.normal_stress == 0.0);
    CHECK(u.tangent.nn == 0.0);
    // Opening further carries nothing; closing past contact carries compression only, and reports the re-closing.
    u = update_contact(p, length, u.state, 1e-4, 1e-4);
    CHECK(u.state.normal_stress == 0.0);
    CHECK(u.state.tangential_stress == 0.0);
    const double back = -u.state.normal_strain - 1e-4;
    u = update_contact(p, length, u.state, back, 0.0);
    CHECK((u.events & event_reclosed) != 0);
    CHECK(u.state.normal_stress == doctest::Approx(-p.normal_modulus * 1e-4));
    // Coulomb: |σ_t| ≤ η |σ_n|, no cohesion.
    u = update_contact(p, length, u.state, 0.0, 1e-2);
    CHECK(std::abs(u.state.tangential_stress) == doctest::Approx(p.friction * std::abs(u.state.normal_stress)));

    ContactState t;
    t = update_contact(p, length, t, -1e6 / p.normal_modulus, 0.0).state;
    const ContactUpdate sheared = update_contact(p, length, t, 0.0, 1.01 * p.tangential_cutoff / length);
    CHECK(sheared.state.mode == ContactMode::broken_shear);
    CHECK((sheared.events & event_broken_shear) != 0);
    CHECK(std::abs(sheared.state.tangential_stress) <= p.friction * 1e6 * (1 + 1e-12));
}

TEST_CASE("a bond crushed in compression and then broken in shear keeps its normal stress: crushing is permanent") {
    ContactParams p = rockdem::test::akiyoshi();
    p.tangential_cutoff = 1e-6;  // a shear break within reach of the compressed contact
    ContactState s;
    // Past the compression peak, on the linear softening branch: ε_n^p < 0.
    s = update_contact(p, length, s, -1.2 * p.compression_strength / p.normal_modulus, 0.0).state;
    REQUIRE(s.normal_plastic_strain < 0.0);
    const double crushed_stress = s.normal_stress;
    const ContactUpdate broken = update_contact(p, length, s, 0.0, 2.0 * p.tangential_cutoff / length);
    REQUIRE(broken.state.mode == ContactMode::broken_shear);
    // The frictional contact carries the bonded stress on, not E_n × the whole overlap.
    CHECK(broken.state.normal_stress == doctest::Approx(crushed_stress).epsilon(1e-12));
    CHECK(std::abs(broken.state.normal_stress) < p.compression_strength);
    // Unloading opens it at the crushed length: ε_n = ε_n^p.
    const double to_crushed = s.normal_plastic_strain - s.normal_strain;
    CHECK(update_contact(p, length, broken.state, to_crushed * 0.999, 0.0).state.normal_stress < 0.0);
    CHECK(update_contact(p, length, broken.state, to_crushed * 1.001, 0.0).state.normal_stress == 0.0);
}

TEST_SUITE_END();
