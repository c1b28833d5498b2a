// The linear parallel-bond model of Potyondy & Cundall, "A bonded-particle model for rock",
// IJRMMS 41 (2004) 1329–1364, §2.2 (PFC2D's `linearpbond`), in 2D with out-of-plane thickness t:
// a linear contact (normal and shear springs, no tension, Coulomb slip with μ) in parallel with
// a bond, a beam section of radius R̄ = λ̄ min(R_A, R_B) glued between the two disks, that
// carries a force and a moment and breaks once the largest normal or shear stress on its
// periphery reaches its strength; after a break the linear contact remains.
//
// Conventions are rockdem's (contact_geometry.h): n points from disk i to disk j, the opening
// g_n and slip g_t are those of the paper's law, forces are those on disk i along n and s
// (tension positive), θ_rel = θ_j − θ_i. The bond's moment M̄ acts on disk i and −M̄ on disk j;
// each disk also takes R × (its shear force) as the paper's law's contacts do.
//
// Like update_contact, a pure function: parameters, the bond's section, the previous state and
// the step's relative motion in; the new state, the forces, the tangent and the events out.
#pragma once

#include "sim/law/contact_law.h"
#include "sim/law/law_number.h"
#include "sim/law/law_step.h"
#include "sim/support/random.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace rockdem::sim {

// A strength drawn per bond from a normal distribution (Pa): P&C's σ̄_c and τ̄_c.
struct StrengthSpread {
    double mean = 0.0, deviation = 0.0;
};

struct ParallelBondParams {
    // The linear contact: normal stiffness from the effective modulus E_c, shear stiffness from
    // the ratio k_n/k_s; μ, the Coulomb coefficient of sliding.
    double contact_modulus = 0.0;      // E_c, Pa
    double stiffness_ratio = 1.0;      // k_n / k_s
    double friction = 0.0;             // μ
    // The bond: its radius multiplier λ̄, its modulus Ē_c (k̄_n = Ē_c / (R_A + R_B)), the ratio
    // k̄_n / k̄_s, and the strengths of its normal and shear stresses.
    double radius_multiplier = 1.0;    // λ̄
    double bond_modulus = 0.0;         // Ē_c, Pa
    double bond_stiffness_ratio = 1.0; // k̄_n / k̄_s
    StrengthSpread tensile_strength;   // σ̄_c, Pa
    StrengthSpread shear_strength;     // τ̄_c, Pa
};

// The law's numbers (law_number.h), at material.parallel_bond.<key>.
using LawNumber = LawNumberOf<ParallelBondParams>;
inline constexpr LawNumber parallel_bond_numbers[] = {
    {"contact_modulus", "E_c", "Pa", 1e3, 1e14, false, false, LawNumberScale::modulus,
     "the linear contact's modulus: k_n = E_c 2 min(R_A, R_B) t / (R_A + R_B)", [](ParallelBondParams& p) -> double& { return p.contact_modulus; }},
    {"stiffness_ratio", "k_n/k_s", "", 0.0, 100.0, true, false, LawNumberScale::kept, "the linear contact's normal over shear stiffness",
     [](ParallelBondParams& p) -> double& { return p.stiffness_ratio; }},
    {"friction", "μ", "", 0.0, 10.0, false, false, LawNumberScale::kept, "the linear contact's Coulomb coefficient",
     [](ParallelBondParams& p) -> double& { return p.friction; }},
    {"radius_multiplier", "λ̄", "", 0.0, 10.0, true, false, LawNumberScale::kept, "the bond's radius R̄ = λ̄ min(R_A, R_B)",
     [](ParallelBondParams& p) -> double& { return p.radius_multiplier; }},
    {"bond_modulus", "Ē_c", "Pa", 1e3, 1e14, false, false, LawNumberScale::modulus, "the bond's modulus: k̄_n = Ē_c / (R_A + R_B)",
     [](ParallelBondParams& p) -> double& { return p.bond_modulus; }},
    {"bond_stiffness_ratio", "k̄_n/k̄_s", "", 0.0, 100.0, true, false, LawNumberScale::kept, "the bond's normal over shear stiffness",
     [](ParallelBondParams& p) -> double& { return p.bond_stiffness_ratio; }},
    {"tensile_strength.mean", "σ̄_c", "Pa", 0.0, 1e12, false, false, LawNumberScale::stress,
     "the mean of the bonds' tensile strengths, drawn per bond from a normal distribution (specimen.seed)",
     [](ParallelBondParams& p) -> double& { return p.tensile_strength.mean; }},
    {"tensile_strength.deviation", "sd", "Pa", 0.0, 1e12, false, false, LawNumberScale::stress, "their standard deviation (below zero a draw is 0)",
     [](ParallelBondParams& p) -> double& { return p.tensile_strength.deviation; }},
    {"shear_strength.mean", "τ̄_c", "Pa", 0.0, 1e12, false, false, LawNumberScale::stress, "the mean of the bonds' shear strengths",
     [](ParallelBondParams& p) -> double& { return p.shear_strength.mean; }},
    {"shear_strength.deviation", "sd", "Pa", 0.0, 1e12, false, false, LawNumberScale::stress, "their standard deviation",
     [](ParallelBondParams& p) -> double& { return p.shear_strength.deviation; }},
};

// One bond's fixed geometry, stiffnesses and strengths, set when it is made.
struct BondSection {
    double radius = 0.0;            // R̄ = λ̄ min(R_A, R_B), m
    double area = 0.0;              // Ā = 2 R̄ t, m²
    double inertia = 0.0;           // Ī = (2/3) R̄³ t, m⁴: a rectangle 2R̄ wide and t deep, bent in the plane
    double normal_stiffness = 0.0;  // k_n of the linear contact, N/m
    double shear_stiffness = 0.0;   // k_s, N/m
    double bond_normal_stiffness = 0.0;  // k̄_n, Pa/m
    double bond_shear_stiffness = 0.0;   // k̄_s, Pa/m
    double tensile_strength = 0.0;  // σ̄_c of this bond, Pa
    double shear_strength = 0.0;    // τ̄_c of this bond, Pa
};

// The section of a bond between disks of radii `ra` and `rb`, `thickness` t, with the
// strengths drawn for it.
BondSection bond_section(const ParallelBondParams& p, double ra, double rb, double thickness, double tensile_strength,
                         double shear_strength);

// A strength from its spread: normal, from two uniform draws of `random` (Box–Muller), and
// never below zero (a bond of no strength breaks at its first load).
double draw_strength(const StrengthSpread& spread, Random& random);

struct ParallelBondState {
    ContactMode mode = ContactMode::bonded;  // bonded, broken_tension or broken_shear (or frictional: never bonded)
    double contact_shear = 0.0;  // F_s of the linear contact, N
    double bond_normal = 0.0;    // F̄_n, N (tension positive)
    double bond_shear = 0.0;     // F̄_s, N
    double bond_moment = 0.0;    // M̄, N m, on disk i
    double opening = 0.0;        // g_n at the last step, m (the solvers keep it: the next step's increment is from it)
    std::uint32_t history = event_none;
};

// The pair's motion over one step: the surface gap d − R_A − R_B at its end (negative where the
// disks overlap) and the increments of g_n, g_t (m) and θ_rel (rad) over the step.
struct PairMotion {
    double gap = 0.0;
    double normal_increment = 0.0;
    double shear_increment = 0.0;
    double rotation_increment = 0.0;
};

// The largest normal (tension positive) and shear stresses on the bond's periphery, Pa:
// σ̄ = F̄_n / Ā + |M̄| R̄ / Ī, τ̄ = |F̄_s| / Ā.
struct BondStress {
    double tensile = 0.0, shear = 0.0;
};
BondStress bond_stress(const BondSection& section, const ParallelBondState& state);

// The linear contact alone, between two disks or a disk and a platen: a no-tension normal spring
// of stiffness k_n on the surface gap (negative where they overlap) and a shear spring k_s
// whose force slides at μ |F_n|.
struct LinearContact {
    double normal_force = 0.0;  // ≤ 0, N (tension positive)
    double shear_force = 0.0;   // N
    double normal_tangent = 0.0, shear_tangent = 0.0;  // N/m; 0 while apart (and the shear's while sliding)
    double shear_normal_tangent = 0.0;  // dF_s/dg_n while sliding (F_s = ±μ |F_n|), N/m; else 0
};
LinearContact update_linear_contact(double normal_stiffness, double shear_stiffness, double friction, double gap,
                                    double previous_shear_force, double shear_increment);

// PFC's disk–platen contact stiffness: a bar of modulus E_c, 2R t in section and R long (the
// disk's radius to the platen), k_n = 2 E_c t.
inline double platen_normal_stiffness(const ParallelBondParams& p, double thickness) { return 2.0 * p.contact_modulus * thickness; }

struct ParallelBondUpdate {
    ParallelBondState state;
    double normal_force = 0.0;  // on disk i along n: the linear contact's and the bond's, N
    double shear_force = 0.0;   // along s, N
    double moment = 0.0;        // the bond's M̄ on disk i, N m
    // d(normal_force, shear_force, moment)/d(g_n, g_t, θ_rel) at the step's end (N/m, N/m, N m/rad):
    // diagonal but for the sliding linear contact's dF_s/dg_n; its shear term is 0 while it slides.
    double normal_tangent = 0.0, shear_tangent = 0.0, rotation_tangent = 0.0;
    double shear_normal_tangent = 0.0;
    std::uint32_t events = event_none;
};

// One step: the linear contact from the gap (compression only) and its shear spring, limited
// by μ × its normal force; the bond's force and moment by their increments; the bond breaks in
// tension where σ̄ ≥ σ̄_c, else in shear where τ̄ ≥ τ̄_c (checked after the increment), and then
// carries nothing from that step on.
ParallelBondUpdate update_parallel_bond(const ParallelBondParams& p, const BondSection& section, const ParallelBondState& previous,
                                        const PairMotion& motion);

// The parallel bond as the solvers' policy (law_step.h): its own state per contact, the bond's
// couple on the disks, and a section per contact made with it.
struct ParallelBondLaw {
    using State = ParallelBondState;
    static constexpr bool has_couple = true;
    static constexpr bool has_softening_branch = false;

    const ParallelBondParams& params;
    const std::vector<BondSection>& sections;  // per contact
    double thickness;                          // t, m

    LawForces step(std::size_t k, State& state, const PairStep& m) const {
        const ParallelBondUpdate u =
            update_parallel_bond(params, sections[k], state, {m.gap, m.opening - state.opening, m.slip_increment, m.rotation_increment});
        state = u.state;
        state.opening = m.opening;
        LawForces out;
        out.normal_force = u.normal_force;
        out.shear_force = u.shear_force;
        out.moment = u.moment;
        out.rotation_tangent = u.rotation_tangent;
        out.touching = is_bonded(state.mode) || m.gap < 0.0;
        out.outcome.events = u.events;
        out.outcome.tangent = {u.normal_tangent / thickness, 0.0, u.shear_normal_tangent / thickness, u.shear_tangent / thickness};  // over ℓ t, per strain g/ℓ
        return out;
    }
    void show(std::size_t, const State& state, const LawForces& forces, double area, ContactState& shown) const {
        shown.mode = state.mode;
        shown.history = state.history;
        shown.in_touch = forces.touching;
        shown.normal_stress = forces.normal_force / area;
        shown.tangential_stress = forces.shear_force / area;
    }
    // PFC's disk–platen contact is the linear one, on the true gap; its shear force is kept as
    // σ_t ℓ t, what pictures read.
    ContactOutcome platen_step(ContactState& state, const PlatenStep& m) const {
        const double area = m.length * thickness;
        const double kn = platen_normal_stiffness(params, thickness);
        const LinearContact linear =
            update_linear_contact(kn, kn / params.stiffness_ratio, params.friction, m.gap, state.tangential_stress * area, m.slip_increment);
        state.in_touch = m.gap < 0.0;
        state.normal_stress = linear.normal_force / area;
        state.tangential_stress = linear.shear_force / area;
        ContactOutcome out;
        out.tangent = {linear.normal_tangent / thickness, 0.0, linear.shear_normal_tangent / thickness, linear.shear_tangent / thickness};
        return out;
    }
    // A contact apart (unbonded) is closed where its gap is below `touch` × ℓ.
    ContactTangent newton_tangent(std::size_t k, const State& state, const LawForces& forces, const PairStep& m, double touch) const {
        if (!is_bonded(state.mode) && m.gap >= 0.0 && m.gap < touch * m.length)
            return {sections[k].normal_stiffness / thickness, 0.0, 0.0, sections[k].shear_stiffness / thickness};
        return forces.outcome.tangent;
    }
    ContactTangent platen_newton_tangent(const ContactState&, const ContactOutcome& outcome, const PlatenStep& m, double touch) const {
        if (m.gap >= 0.0 && m.gap < touch * m.length) {
            const double kn = platen_normal_stiffness(params, thickness);
            return {kn / thickness, 0.0, 0.0, kn / params.stiffness_ratio / thickness};
        }
        return outcome.tangent;
    }
    // A bonded contact breaks where its periphery's normal or shear stress reaches its strength;
    // both are linear in the motion while it holds (the moment keeping its sign).
    double steps_to_limit(std::size_t k, const State& now, const State& before, double at_least) const {
        double next = std::numeric_limits<double>::infinity();
        if (!is_bonded(now.mode)) return next;
        const BondStress s = bond_stress(sections[k], now), s0 = bond_stress(sections[k], before);
        const auto reach = [&](double stress, double stress_before, double strength) {
            const double rise = stress - stress_before, room = strength - stress;
            if (rise > 0.0 && room > 0.0 && room / rise >= at_least) next = std::min(next, room / rise);
        };
        reach(s.tensile, s0.tensile, sections[k].tensile_strength);
        reach(s.shear, s0.shear, sections[k].shear_strength);
        return next;
    }
    // The bond's and the linear contact's, as if both act: the time step holds from the stiffest state on.
    double normal_stiffness(std::size_t k) const { return sections[k].bond_normal_stiffness * sections[k].area + sections[k].normal_stiffness; }
    double shear_stiffness(std::size_t k) const { return sections[k].bond_shear_stiffness * sections[k].area + sections[k].shear_stiffness; }
    double bending_stiffness(std::size_t k) const { return sections[k].bond_normal_stiffness * sections[k].inertia; }
};

}  // namespace rockdem::sim
