#include "sim/law/contact_law.h"

#include "sim/support/checks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace rockdem::sim {

namespace {

// pow(base, exponent), without the call where its value is exact and plain: the base 1 (a
// tension law before its first yield, α = 0 with b5 = 1, in every preset) and the exponent
// 1. pow was 16 % of an implicit hexagonal run and 23 % of the explicit one.
double power(double base, double exponent) {
    if (base == 1.0) return 1.0;
    if (exponent == 1.0) return base;
    return std::pow(base, exponent);
}

}  // namespace

double plastic_function(const PlasticFunction& h, double alpha) {
    // b1 = 0 (no power term: the compression and shear laws of every preset) adds 0 × pow.
    const double power_term = h.b1 == 0.0 ? 0.0 : h.b1 * power(alpha + h.b5, h.b4);
    return power_term + h.b2 * alpha + h.b3;
}

double plastic_function_slope(const PlasticFunction& h, double alpha) {
    // b4 = 0 makes the power term a constant; pow(0, -1) would otherwise poison it.
    if (h.b4 == 0.0 || h.b1 == 0.0) return h.b2;
    return h.b1 * h.b4 * power(alpha + h.b5, h.b4 - 1.0) + h.b2;
}

double tension_yield(const ContactParams& p, double alpha_t) {
    return std::max(0.0, p.tension_strength + plastic_function(p.tension, alpha_t));
}

double compression_yield(const ContactParams& p, double alpha_c) {
    return std::max(0.0, p.compression_strength + plastic_function(p.compression, alpha_c));
}

// One-sided at the kinks of σ_n = 0: a contact at exactly zero normal stress is taken as tensile.
double shear_pressure_slope(const ContactParams& p, double normal_stress) {
    switch (p.shear_pressure) {
        case ShearPressure::signed_stress: return -1.0;
        case ShearPressure::compression_only: return normal_stress < 0.0 ? -1.0 : 0.0;
        case ShearPressure::paper_sign: return 1.0;
        case ShearPressure::magnitude: return normal_stress < 0.0 ? -1.0 : 1.0;
    }
    return -1.0;
}

double shear_yield(const ContactParams& p, double alpha_s, double normal_stress) {
    return std::max(0.0, shear_limit(p, normal_stress) + plastic_function(p.shear, alpha_s));
}

namespace {

struct YieldPoint {
    double strength;  // Y(α)
    double slope;     // dY/dα (0 where the floor is active)
    double plastic;   // H(α)
};

YieldPoint yield_point(const PlasticFunction& h, double limit, double alpha) {
    const double plastic = plastic_function(h, alpha);
    const double unfloored = limit + plastic;
    if (unfloored <= 0.0) return {0.0, 0.0, plastic};
    return {unfloored, plastic_function_slope(h, alpha), plastic};
}

// H is convex when b1 b4 (b4 − 1) ≥ 0; then the residual is concave and has one root in
// the bracket (model.md §3). Otherwise the first sign change is located by a scan.
bool residual_is_concave(const PlasticFunction& h) { return h.b1 * h.b4 * (h.b4 - 1.0) >= 0.0; }

constexpr int scan_intervals = 64;
constexpr int max_iterations = 200;

}  // namespace

ReturnMapping return_map(double modulus, const PlasticFunction& h, double limit, double trial, double alpha) {
    const auto residual = [&](double dg) { return trial - modulus * dg - yield_point(h, limit, alpha + dg).strength; };

    // r(0) > 0 (the trial is outside) and r(trial/E) = −Y ≤ 0: the root is bracketed.
    double lo = 0.0;
    double hi = trial / modulus;
    std::optional<YieldPoint> at_start;  // Y at Δγ = 0, once evaluated
    if (residual_is_concave(h)) {
        // A strength already on its zero floor that stays there to Δγ = trial/E (Y convex: on
        // the floor over the whole bracket) has its root at that end, where the iteration below
        // gets by bisection alone, in about 53 steps: Newton's step from 0 lands on the root but
        // fails the test of halving the step before last. Every contact softened to nothing
        // (sliding at zero strength) took those each step: 20 % of an implicit hexagonal run.
        at_start = yield_point(h, limit, alpha);
        if (at_start->strength == 0.0) {
            const YieldPoint end = yield_point(h, limit, alpha + hi);
            if (end.strength == 0.0) {
                ReturnMapping out;
                out.floored = true;
                out.plastic_multiplier = hi;
                out.plastic_value = end.plastic;
                out.start_slope = at_start->slope;
                return out;
            }
        }
    } else {
        double previous = lo;
        for (int k = 1; k <= scan_intervals; ++k) {
            const double x = hi * k / scan_intervals;
            if (residual(x) <= 0.0) {
                lo = previous;
                hi = x;
                break;
            }
            previous = x;
        }
    }

    // Bracketed Newton (rtsafe): Newton steps that leave the bracket or stall are replaced
    // by bisection, so the sudden drop of E + H' < 0 is found where plain Newton diverges.
    const double tolerance = 1e-13 * trial;
    double x = lo;
    double step_before_last = hi - lo;
    double last_step = step_before_last;
    // The power function dominates the law's cost (16 % of an implicit hexagonal run in pow), so
    // the yield point at Δγ = 0 and at the root are taken from the iteration where it met them.
    double evaluated_at = std::numeric_limits<double>::quiet_NaN();
    YieldPoint y{};
    std::optional<double> start_slope;
    for (int iteration = 0; iteration < max_iterations; ++iteration) {
        y = x == 0.0 && at_start ? *at_start : yield_point(h, limit, alpha + x);
        evaluated_at = x;
        if (x == 0.0) start_slope = y.slope;
        const double r = trial - modulus * x - y.strength;
        if (std::abs(r) <= tolerance) break;
        if (r > 0.0) lo = x; else hi = x;
        const double derivative = -modulus - y.slope;
        const double newton = derivative != 0.0 ? x - r / derivative : hi + 1.0;
        const bool newton_inside = newton > lo && newton <= hi;  // hi itself is the root on the zero floor
        const bool newton_converging = std::abs(2.0 * r / derivative) < std::abs(step_before_last);
        step_before_last = last_step;
        if (newton_inside && newton_converging) {
            last_step = newton - x;
            x = newton;
        } else {
            last_step = 0.5 * (hi - lo);
            x = lo + last_step;
        }
        if (hi - lo <= 1e-16 * hi) break;
    }

    const YieldPoint converged = x == evaluated_at ? y : yield_point(h, limit, alpha + x);
    ReturnMapping out;
    out.floored = converged.strength == 0.0;
    out.plastic_multiplier = out.floored ? trial / modulus : x;  // the exact root on the zero floor
    out.yield_strength = converged.strength;
    out.hardening_slope = converged.slope;
    out.plastic_value = out.floored ? plastic_function(h, alpha + out.plastic_multiplier) : converged.plastic;
    out.start_slope = start_slope ? *start_slope : yield_point(h, limit, alpha).slope;
    out.unstable = modulus + converged.slope < 0.0;
    return out;
}

namespace {

// Remembers an event in the contact's history and reports it only the first time.
std::uint32_t first_time(std::uint32_t& history, std::uint32_t event) {
    if (history & event) return event_none;
    history |= event;
    return event;
}

// One normal branch (tension: sign +1, compression: sign −1). Updates ε^p and α, returns
// the stress and the tangent dσ_n/dε_n, and flags events.
struct NormalBranch {
    const PlasticFunction& h;
    double strength;
    double& alpha;
    double& h_value;  // cached H(α)
    std::uint32_t yield_event, softened_event;
};

double cached(double& h_value, const PlasticFunction& h, double alpha) {
    if (std::isnan(h_value)) h_value = plastic_function(h, alpha);
    return h_value;
}

void update_bonded(const ContactParams& p, double length, ContactState& s, ContactOutcome& u) {
    const double en = p.normal_modulus;
    const double trial_n = en * (s.normal_strain - s.normal_plastic_strain);
    const bool tensile = trial_n > 0.0;
    NormalBranch branch = tensile
        ? NormalBranch{p.tension, p.tension_strength, s.alpha_tension, s.h_tension, event_yield_tension, event_softened_tension}
        : NormalBranch{p.compression, p.compression_strength, s.alpha_compression, s.h_compression,
                       event_yield_compression, event_softened_compression};
    const double sign_n = tensile ? 1.0 : -1.0;

    s.normal_stress = trial_n;
    u.tangent.nn = en;
    if (std::abs(trial_n) > std::max(0.0, branch.strength + cached(branch.h_value, branch.h, branch.alpha))) {
        const ReturnMapping rm = return_map(en, branch.h, branch.strength, std::abs(trial_n), branch.alpha);
        s.normal_plastic_strain += sign_n * rm.plastic_multiplier;
        branch.alpha += rm.plastic_multiplier;
        branch.h_value = rm.plastic_value;
        // On the zero floor the root is Δγ = |σ_tr|/E exactly: keep σ exactly zero.
        s.normal_stress = rm.floored ? 0.0 : sign_n * (std::abs(trial_n) - en * rm.plastic_multiplier);
        u.events |= first_time(s.history, branch.yield_event);
        const bool snapped = en + rm.start_slope < 0.0;
        if (snapped) u.events |= event_sudden_drop;
        if (rm.floored) u.events |= first_time(s.history, branch.softened_event);
        u.unstable |= rm.unstable || snapped;
        u.tangent.nn = rm.unstable ? 0.0 : en * rm.hardening_slope / (en + rm.hardening_slope);
    }

    if (s.normal_strain * length > p.normal_cutoff) {
        s.mode = ContactMode::broken_tension;
        u.events |= first_time(s.history, event_broken_tension);
        return;
    }

    const double et = p.tangential_modulus;
    const double limit = shear_limit(p, s.normal_stress);
    const double trial_t = et * (s.tangential_strain - s.tangential_plastic_strain);
    const double sign_t = trial_t >= 0.0 ? 1.0 : -1.0;
    s.tangential_stress = trial_t;
    u.tangent.tt = et;
    u.tangent.tn = 0.0;
    if (std::abs(trial_t) > std::max(0.0, limit + cached(s.h_shear, p.shear, s.alpha_shear))) {
        const ReturnMapping rm = return_map(et, p.shear, limit, std::abs(trial_t), s.alpha_shear);
        s.tangential_plastic_strain += sign_t * rm.plastic_multiplier;
        s.alpha_shear += rm.plastic_multiplier;
        s.h_shear = rm.plastic_value;
        s.tangential_stress = rm.floored ? 0.0 : sign_t * (std::abs(trial_t) - et * rm.plastic_multiplier);
        u.events |= first_time(s.history, event_yield_shear);
        const bool snapped = et + rm.start_slope < 0.0;
        if (snapped) u.events |= event_sudden_drop;
        if (rm.floored) u.events |= first_time(s.history, event_softened_shear);
        u.unstable |= rm.unstable || snapped;
        if (rm.unstable) {
            u.tangent.tt = 0.0;
        } else {
            // Implicit differentiation of E_t(ε_t − ε_t^p) = ±Y_S(α_S, p(σ_n)).
            const double denominator = et + rm.hardening_slope;
            u.tangent.tt = et * rm.hardening_slope / denominator;
            const double dyield_dstress = rm.floored ? 0.0 : p.friction * shear_pressure_slope(p, s.normal_stress);
            u.tangent.tn = sign_t * dyield_dstress * et / denominator * u.tangent.nn;
        }
    }

    if (std::abs(s.tangential_strain) * length > p.tangential_cutoff) {
        s.mode = ContactMode::broken_shear;
        u.events |= first_time(s.history, event_broken_shear);
    }
}

// Unilateral penalty contact on the geometric overlap with Coulomb friction, no cohesion.
void update_frictional(const ContactParams& p, double tangential_increment, ContactState& s, ContactOutcome& u) {
    const double overlap = -(s.normal_strain + s.initial_gap_strain);
    const bool was_touching = s.in_touch;
    s.in_touch = overlap > 0.0;
    u.tangent = {};
    if (!s.in_touch) {
        s.normal_stress = 0.0;
        s.tangential_stress = 0.0;
        s.tangential_plastic_strain = s.tangential_strain;
        return;
    }
    if (!was_touching && s.mode != ContactMode::frictional) u.events |= event_reclosed;
    const double en = p.normal_modulus;
    const double et = p.tangential_modulus;
    s.normal_stress = -en * overlap;
    u.tangent.nn = en;
    const double trial_t = s.tangential_stress + et * tangential_increment;
    const double limit = p.friction * en * overlap;
    if (std::abs(trial_t) <= limit) {
        s.tangential_stress = trial_t;
        u.tangent.tt = et;
    } else {
        const double sign_t = trial_t >= 0.0 ? 1.0 : -1.0;
        s.tangential_stress = sign_t * limit;
        u.tangent.tn = -sign_t * p.friction * en;
    }
    s.tangential_plastic_strain = s.tangential_strain - s.tangential_stress / et;
}

}  // namespace

ContactOutcome update_contact_in_place(const ContactParams& params, double length, ContactState& s,
                                       double normal_strain_increment, double tangential_strain_increment) {
    ContactOutcome u;
    s.normal_strain += normal_strain_increment;
    s.tangential_strain += tangential_strain_increment;
    double frictional_increment = tangential_strain_increment;
    if (is_bonded(s.mode)) {
        update_bonded(params, length, s, u);
        // The return mapping only accumulates damage (model.md §3): α ≥ 0 and never NaN.
        ROCKDEM_CHECK(s.alpha_tension >= 0.0 && s.alpha_compression >= 0.0 && s.alpha_shear >= 0.0, "damage α ≥ 0 after the return mapping");
        if (is_bonded(s.mode)) return u;
        // Broken in this step: friction takes over from the bonded shear stress of this step
        // (which already holds the increment), capped by Coulomb on the geometric overlap.
        // Crushing is permanent: the overlap counts from the compressive plastic strain, so
        // the normal stress carries on from the bonded one instead of springing back to the
        // elastic value (measured: a 333 MPa spike in an irregular compression test).
        s.initial_gap_strain -= std::min(0.0, s.normal_plastic_strain);
        s.in_touch = true;
        u.unstable = false;
        frictional_increment = 0.0;
    }
    update_frictional(params, frictional_increment, s, u);
    return u;
}

ContactUpdate update_contact(const ContactParams& params, double length, const ContactState& previous,
                             double normal_strain_increment, double tangential_strain_increment) {
    ContactUpdate u;
    u.state = previous;
    static_cast<ContactOutcome&>(u) = update_contact_in_place(params, length, u.state, normal_strain_increment, tangential_strain_increment);
    return u;
}

}  // namespace rockdem::sim
