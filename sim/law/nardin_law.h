// The paper's law (contact_law.h) as the solvers' policy (law_step.h): its state is what
// pictures read, and it puts no couple of its own on the disks.
#pragma once

#include "sim/law/contact_law.h"
#include "sim/law/law_step.h"

#include <cstddef>
#include <limits>

namespace rockdem::sim {

struct NardinLaw {
    using State = ContactState;
    static constexpr bool has_couple = false;
    static constexpr bool has_softening_branch = true;

    const ContactParams& params;
    double thickness;  // t, m

    LawForces step(std::size_t, State& state, const PairStep& m) const {
        LawForces out;
        // model.md §2: ε_n from the creation distance, Δε_t from the contact points' slip.
        const double strain = m.opening / m.length;
        out.outcome = update_contact_in_place(params, m.length, state, strain - state.normal_strain, m.slip_increment / m.length);
        const double area = m.length * thickness;  // w t
        out.normal_force = state.normal_stress * area;  // positive pulls the disks together
        out.shear_force = state.tangential_stress * area;
        out.touching = is_bonded(state.mode) || state.in_touch;
        return out;
    }
    void show(std::size_t, const State&, const LawForces&, double, ContactState&) const {}  // the state is shown as it is
    // model.md §2 with R̄ = R_i: the law itself, its opening from the gap at creation.
    ContactOutcome platen_step(ContactState& state, const PlatenStep& m) const {
        const double strain = (m.gap - m.rest_gap) / m.length;
        const ContactUpdate u = update_contact(params, m.length, state, strain - state.normal_strain, m.slip_increment / m.length);
        state = u.state;
        return u;
    }
    // A frictional contact apart is closed where its gap strain ε_n + ε_gap is below `touch`.
    ContactTangent newton_tangent(std::size_t, const State& state, const LawForces& forces, const PairStep&, double touch) const {
        return closed_or(state, forces.outcome, touch);
    }
    ContactTangent platen_newton_tangent(const ContactState& state, const ContactOutcome& outcome, const PlatenStep&, double touch) const {
        return closed_or(state, outcome, touch);
    }
    // Limits from which the law hardens are crossed within a step, Newton following the kink
    // of the tangent: landing on them too made the Akiyoshi Brazilian disk's 633 yields 476
    // steps and 173 factorizations (118 and 80 without), the Akiyoshi irregular compression 218
    // steps (51), at the same peaks. So only an elastic bonded contact's limits from which the
    // law softens count, from its stress change in the last step (the response is linear there).
    double steps_to_limit(std::size_t, const State& now, const State& before, double at_least) const {
        double next = std::numeric_limits<double>::infinity();
        if (!is_bonded(now.mode) || now.alpha_tension != before.alpha_tension || now.alpha_compression != before.alpha_compression ||
            now.alpha_shear != before.alpha_shear)
            return next;
        const auto reach = [&](double steps, const PlasticFunction& h, double alpha) {
            if (steps >= at_least && steps < next && plastic_function_slope(h, alpha) < 0.0) next = steps;
        };
        const double dn = now.normal_stress - before.normal_stress;
        if (dn * now.normal_stress > 0.0) {
            const bool tension = now.normal_stress > 0.0;
            const double strength = tension ? tension_yield(params, now.alpha_tension) : compression_yield(params, now.alpha_compression);
            const double room = strength - std::abs(now.normal_stress);
            if (room > 0.0)
                reach(room / std::abs(dn), tension ? params.tension : params.compression, tension ? now.alpha_tension : now.alpha_compression);
        }
        const double dt = now.tangential_stress - before.tangential_stress;
        if (dt * now.tangential_stress > 0.0) {
            const double room = shear_yield(params, now.alpha_shear, now.normal_stress) - std::abs(now.tangential_stress);
            if (room > 0.0) reach(room / std::abs(dt), params.shear, now.alpha_shear);
        }
        return next;
    }
    double normal_stiffness(std::size_t) const { return params.normal_modulus * thickness; }
    double shear_stiffness(std::size_t) const { return params.tangential_modulus * thickness; }
    double bending_stiffness(std::size_t) const { return 0.0; }

private:
    ContactTangent closed_or(const ContactState& s, const ContactOutcome& o, double touch) const {
        if (!is_bonded(s.mode) && !s.in_touch && -(s.normal_strain + s.initial_gap_strain) > -touch)
            return {params.normal_modulus, 0.0, 0.0, params.tangential_modulus};
        return o.tangent;
    }
};

}  // namespace rockdem::sim
