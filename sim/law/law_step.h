// The seam between a contact law and the solvers: what a law is told of its pair in one step
// and what it gives back, the same for every law. A law (contact_law.h's NardinLaw,
// parallel_bond.h's ParallelBondLaw) is a policy over its own per-contact State:
//
//   using State = …;                           its per-contact state, in Contacts
//   static constexpr bool has_couple;          it puts a couple of its own on the disks
//   LawForces step(k, State&, const PairStep&) one step of contact k, the state updated in place
//   void show(k, const State&, const LawForces&, double area, ContactState& shown)
//                                              what pictures read of contact k (mode, σ over ℓ t)
//   double normal_stiffness(k), shear_stiffness(k), bending_stiffness(k)
//                                              the elastic stiffnesses (N/m, N/m, N m/rad) for the
//                                              time step and the dashpots
//   ContactOutcome platen_step(ContactState&, const PlatenStep&)
//                                              a disk against a platen (the law over the platens'
//                                              friction), its state the one pictures read
//   ContactTangent newton_tangent(k, const State&, const LawForces&, const PairStep&, touch)
//   ContactTangent platen_newton_tangent(const ContactState&, const ContactOutcome&, const PlatenStep&, touch)
//                                              the tangent the implicit solver assembles: the law's,
//                                              or where a contact apart is closed to within `touch`
//                                              of its length, its closed stiffness (Newton then sees
//                                              the support the next iterate presses on)
//   double steps_to_limit(k, const State& now, const State& before, double at_least)
//                                              how many more steps like the last (now from before)
//                                              until the contact reaches a limit past which it
//                                              softens or breaks, the first at least `at_least`
//                                              away (infinity: none); the implicit solver lands on it
//   static constexpr bool has_softening_branch;
//                                              its contacts soften along a branch that opening
//                                              control can follow (else a bond breaks outright)
//
// The solvers hold each law once and pick it by LawKind in one place (contact_choice.h's with_law_policy).
#pragma once

#include "sim/law/contact_law.h"

namespace rockdem::sim {

// The pair's motion, from its geometry at the step's end and its velocities over the step.
struct PairStep {
    double length = 0.0;             // ℓ of the contact (Contacts::length), m
    double opening = 0.0;            // g_n = d − d0 since the contact was made, m
    double gap = 0.0;                // d − R_A − R_B, m: negative where the disks overlap
    double slip_increment = 0.0;     // Δg_t over the step, m
    double rotation_increment = 0.0; // Δ(θ_j − θ_i) over the step, rad
};

// A disk against a platen over one step: the platen is the pair's j, n points from the disk to it.
struct PlatenStep {
    double length = 0.0;          // ℓ of the contact (the disk's radius), m
    double gap = 0.0;             // the disk's surface to the platen, m: negative where it overlaps
    double rest_gap = 0.0;        // the gap when the contact was made, m
    double slip_increment = 0.0;  // Δg_t over the step, m
};

// On disk i: the normal force along n (tension positive) and the shear force along s, N; the
// law's own couple M on disk i (−M on disk j), N m, besides R × the shear force each disk takes.
// The tangent at the step's end: outcome.tangent is d(F_n, F_s)/d(g_n, g_t) × ℓ / (ℓ t), the
// paper's law's d(σ, τ)/d(ε_n, ε_t) (Pa), and rotation_tangent dM/dθ_rel (N m/rad).
struct LawForces {
    double normal_force = 0.0, shear_force = 0.0, moment = 0.0;
    double rotation_tangent = 0.0;
    bool touching = false;   // it carries load (bonded, or in touch): the dashpots act
    ContactOutcome outcome;  // the tangent and the step's events
};

}  // namespace rockdem::sim
