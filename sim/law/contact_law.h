// The paper's elasto-plastic contact law (model.md §2-3, paper eqs. 1-7).
//
// Three independent 1-D branches share one contact: normal tension (T), normal
// compression (C) and shear (S). Each has a plastic function
//     H(α) = b1 (α + b5)^b4 + b2 α + b3
// and a yield strength floored at zero. The law is a pure function: it reads the
// parameters, the previous state and a strain increment, and returns the new state,
// the stresses, the algorithmic tangent and the state events of the step.
#pragma once

#include "sim/law/law_number.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace rockdem::sim {

// One branch's yield limit and plastic function. Stresses in Pa, α dimensionless.
struct PlasticFunction {
    double b1 = 0.0;  // Pa
    double b2 = 0.0;  // Pa per unit plastic strain
    double b3 = 0.0;  // Pa
    double b4 = 1.0;  // dimensionless exponent
    double b5 = 0.0;  // dimensionless shift of α
};

double plastic_function(const PlasticFunction& h, double alpha);             // H(α), Pa
double plastic_function_slope(const PlasticFunction& h, double alpha);       // H'(α), Pa

// The pressure p in the shear limit ñ(p) = η (c + p), read from the normal stress σ_n (tension
// positive). The paper writes ñ(σ_n) = η (c + σ_n) without a sign convention (model.md §3).
enum class ShearPressure : std::uint8_t {
    signed_stress,     // p = −σ_n: tension lowers the cohesive part (gone above σ_n = c)
    compression_only,  // p = max(0, −σ_n): compression adds friction, tension takes nothing away
    paper_sign,        // p = +σ_n: the formula read literally with tension positive
    magnitude,         // p = |σ_n|
};

struct ContactParams {
    double normal_modulus = 0.0;       // E_n, Pa
    double tangential_modulus = 0.0;   // E_t, Pa
    double tension_strength = 0.0;     // σ_T, Pa
    double compression_strength = 0.0; // σ_C, Pa
    PlasticFunction tension;
    PlasticFunction compression;
    PlasticFunction shear;
    double cohesion = 0.0;             // c in ñ(p) = η (c + p), Pa
    double friction = 0.0;             // η, dimensionless; also the Coulomb coefficient once broken
    ShearPressure shear_pressure = ShearPressure::compression_only;  // p(σ_n) of ñ(p)
    double normal_cutoff = 0.0;        // g_n,crit, m (traction cut-off)
    double tangential_cutoff = 0.0;    // g_t,crit, m (tangential critical displacement)
};

// The law's numbers (law_number.h): the element's at material.<key>, and those of each
// branch's plastic function at material.<branch>.<key>, their help completed with the branch's
// H(α) and help_after.
inline constexpr LawNumberOf<ContactParams> paper_law_numbers[] = {
    {"normal_modulus", "E_n", "Pa", 1e3, 1e14, false, false, LawNumberScale::modulus, "E_n, the contact element's normal modulus",
     [](ContactParams& p) -> double& { return p.normal_modulus; }},
    {"tangential_modulus", "E_t", "Pa", 1e3, 1e14, false, false, LawNumberScale::modulus, "E_t, the contact element's tangential modulus",
     [](ContactParams& p) -> double& { return p.tangential_modulus; }},
    {"tension.strength", "σ_T", "Pa", 0.0, 1e12, false, false, LawNumberScale::stress, "σ_T, the contact's tension strength",
     [](ContactParams& p) -> double& { return p.tension_strength; }},
    {"compression.strength", "σ_C", "Pa", 0.0, 1e12, false, false, LawNumberScale::stress, "σ_C, the contact's compression strength",
     [](ContactParams& p) -> double& { return p.compression_strength; }},
    {"cohesion", "c", "Pa", 0.0, 1e12, false, false, LawNumberScale::stress, "c in the shear limit ñ(p) = η (c + p)",
     [](ContactParams& p) -> double& { return p.cohesion; }},
    {"friction", "η", "", 0.0, 10.0, false, false, LawNumberScale::kept, "η in ñ(p) = η (c + p); the Coulomb coefficient once broken",
     [](ContactParams& p) -> double& { return p.friction; }},
    {"normal_cutoff", "g_n,crit", "m", 1e-15, 1.0, false, false, LawNumberScale::opening, "g_n,crit: the opening at which a bond breaks in tension",
     [](ContactParams& p) -> double& { return p.normal_cutoff; }},
    {"tangential_cutoff", "g_t,crit", "m", 1e-15, 1.0, false, false, LawNumberScale::opening, "g_t,crit: the slip at which a bond breaks in shear",
     [](ContactParams& p) -> double& { return p.tangential_cutoff; }},
};
struct PlasticNumber {
    LawNumberOf<PlasticFunction> number;
    const char* help_after;
};
inline constexpr PlasticNumber plastic_function_numbers[] = {
    {{"b1", "b1", "Pa", -1e12, 1e12, false, false, LawNumberScale::stress, "b1", [](PlasticFunction& h) -> double& { return h.b1; }}, ""},
    {{"b2", "b2", "Pa", -1e16, 1e16, false, false, LawNumberScale::modulus, "b2", [](PlasticFunction& h) -> double& { return h.b2; }},
     " (Pa per unit plastic strain)"},
    {{"b3", "b3", "Pa", -1e12, 1e12, false, false, LawNumberScale::stress, "b3", [](PlasticFunction& h) -> double& { return h.b3; }}, ""},
    {{"b4", "b4", "", -1e6, 1e6, false, false, LawNumberScale::decay, "exponent b4", [](PlasticFunction& h) -> double& { return h.b4; }},
     "; b1 (α + b5)^b4 must be finite at α = 0 and 1"},
    {{"b5", "b5", "", -1e3, 1e3, false, false, LawNumberScale::kept, "shift b5", [](PlasticFunction& h) -> double& { return h.b5; }},
     "; ≥ 0 when b1 ≠ 0, > 0 when also b4 < 1"},
};

// Yield strengths (model.md §3), floored at zero.
double tension_yield(const ContactParams& p, double alpha_t);
double compression_yield(const ContactParams& p, double alpha_c);
// The shear limit's pressure p(σ_n) and its slope dp/dσ_n, for the reading in `p`. Inline,
// as shear_limit and is_bonded are: every contact update calls them.
inline double shear_pressure(const ContactParams& p, double normal_stress) {
    switch (p.shear_pressure) {
        case ShearPressure::signed_stress: return -normal_stress;
        case ShearPressure::compression_only: return std::max(0.0, -normal_stress);
        case ShearPressure::paper_sign: return normal_stress;
        case ShearPressure::magnitude: return std::abs(normal_stress);
    }
    return -normal_stress;
}
double shear_pressure_slope(const ContactParams& p, double normal_stress);
// ñ(p(σ_n)), not floored, and Y_S; both take the normal stress σ_n (Pa, tension positive).
inline double shear_limit(const ContactParams& p, double normal_stress) {
    return p.friction * (p.cohesion + shear_pressure(p, normal_stress));
}
double shear_yield(const ContactParams& p, double alpha_s, double normal_stress);

enum class ContactMode : std::uint8_t {
    bonded,           // cohesive elasto-plastic element
    broken_tension,   // broke by the traction cut-off; now unilateral frictional
    broken_shear,     // broke by the tangential cut-off; now unilateral frictional
    frictional,       // created touching, never bonded; unilateral frictional
};

inline bool is_bonded(ContactMode mode) { return mode == ContactMode::bonded; }

// Events of one update, as bit flags.
enum ContactEvent : std::uint32_t {
    event_none = 0,
    event_yield_tension = 1u << 0,      // first plastic step in tension
    event_yield_compression = 1u << 1,  // first plastic step in compression
    event_yield_shear = 1u << 2,        // first plastic step in shear
    event_softened_tension = 1u << 3,   // tension strength reached zero
    event_softened_compression = 1u << 4,
    event_softened_shear = 1u << 5,
    event_broken_tension = 1u << 6,     // g_n > g_n,crit
    event_broken_shear = 1u << 7,       // |g_t| > g_t,crit
    event_reclosed = 1u << 8,           // a broken contact came back into compression
    event_sudden_drop = 1u << 9,        // a plastic step taken where E + H' < 0 (snap to the far root)
};

struct ContactState {
    ContactMode mode = ContactMode::bonded;
    double normal_strain = 0.0;          // ε_n = g_n / ℓ, from the creation state (opening positive)
    double tangential_strain = 0.0;      // ε_t = g_t / ℓ
    double normal_plastic_strain = 0.0;  // ε_n^p (shared by tension and compression)
    double tangential_plastic_strain = 0.0;  // ε_t^p
    double alpha_tension = 0.0;
    double alpha_compression = 0.0;
    double alpha_shear = 0.0;
    double initial_gap_strain = 0.0;     // (d0 − R_i − R_j)/ℓ at creation (a bond: the gap only, ≥ 0), for frictional contact;
                                         // a broken bond adds the crushing −min(0, ε_n^p) it had
    double normal_stress = 0.0;          // σ_n, Pa, tension positive
    double tangential_stress = 0.0;      // σ_t, Pa
    // H(α) of each branch at its current α, kept so that an elastic step evaluates no power
    // function (NaN: not computed yet).
    double h_tension = std::numeric_limits<double>::quiet_NaN();
    double h_compression = std::numeric_limits<double>::quiet_NaN();
    double h_shear = std::numeric_limits<double>::quiet_NaN();
    bool in_touch = true;                // a frictional contact is carrying compression
    std::uint32_t history = event_none;  // every event this contact has had (for "first yield" and views)
};

// Algorithmic (consistent) tangent d(σ_n, σ_t)/d(ε_n, ε_t) of the converged step.
struct ContactTangent {
    double nn = 0.0, nt = 0.0, tn = 0.0, tt = 0.0;  // Pa
};

// What one step of the law yields besides the new state.
struct ContactOutcome {
    ContactTangent tangent;
    // A plastic step that started where E + H' < 0: no continuous equilibrium path exists under
    // the prescribed strain, and the step snapped to the far root (the sudden drop). The
    // tangent is then that of the converged state, which is stable on the far side.
    bool unstable = false;
    std::uint32_t events = event_none;
};

struct ContactUpdate : ContactOutcome {
    ContactState state;
};

// One step of the law. `length` is the normalization length ℓ (m): strains are g/ℓ and
// the cut-offs are compared with g = ε ℓ.
ContactUpdate update_contact(const ContactParams& params, double length, const ContactState& previous,
                             double normal_strain_increment, double tangential_strain_increment);
// The same step with `state` updated where it lies: the explicit solver's loop over every
// contact, which would otherwise copy each 120-byte state twice.
ContactOutcome update_contact_in_place(const ContactParams& params, double length, ContactState& state,
                                       double normal_strain_increment, double tangential_strain_increment);

// Backward-Euler return mapping of one 1-D branch (Simo & Hughes ch. 1):
// the smallest Δγ > 0 with |σ_tr| − E Δγ − Y(α + Δγ) = 0, where Y = max(0, limit + H).
struct ReturnMapping {
    double plastic_multiplier = 0.0;  // Δγ
    double yield_strength = 0.0;      // Y(α + Δγ)
    double hardening_slope = 0.0;     // dY/dα at the converged state (0 where floored)
    double start_slope = 0.0;         // dY/dα at the start (Δγ = 0): E + this < 0 is the sudden drop
    double plastic_value = 0.0;       // H(α + Δγ), for the caller's cache
    bool floored = false;             // Y hit its zero floor
    bool unstable = false;            // E + dY/dα < 0 at the converged state (only at a non-simple root)
};

ReturnMapping return_map(double modulus, const PlasticFunction& h, double limit, double trial_stress_magnitude,
                         double alpha);

}  // namespace rockdem::sim
