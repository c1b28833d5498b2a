#include "sim/law/parallel_bond.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rockdem::sim {

BondSection bond_section(const ParallelBondParams& p, double ra, double rb, double thickness, double tensile_strength,
                         double shear_strength) {
    BondSection s;
    s.radius = p.radius_multiplier * std::min(ra, rb);
    s.area = 2.0 * s.radius * thickness;
    s.inertia = 2.0 / 3.0 * s.radius * s.radius * s.radius * thickness;
    // P&C's 2D contact stiffness: a bar of the contact's modulus, 2R̃ t in section (R̃ the
    // smaller radius) and R_A + R_B long.
    s.normal_stiffness = p.contact_modulus * 2.0 * std::min(ra, rb) * thickness / (ra + rb);
    s.shear_stiffness = s.normal_stiffness / p.stiffness_ratio;
    s.bond_normal_stiffness = p.bond_modulus / (ra + rb);
    s.bond_shear_stiffness = s.bond_normal_stiffness / p.bond_stiffness_ratio;
    s.tensile_strength = tensile_strength;
    s.shear_strength = shear_strength;
    return s;
}

double draw_strength(const StrengthSpread& spread, Random& random) {
    // Box–Muller; 1 − u keeps the logarithm's argument in (0, 1].
    const double u = 1.0 - random.uniform(), v = random.uniform();
    const double normal = std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
    return std::max(0.0, spread.mean + spread.deviation * normal);
}

BondStress bond_stress(const BondSection& section, const ParallelBondState& state) {
    return {state.bond_normal / section.area + std::abs(state.bond_moment) * section.radius / section.inertia,
            std::abs(state.bond_shear) / section.area};
}

LinearContact update_linear_contact(double normal_stiffness, double shear_stiffness, double friction, double gap,
                                    double previous_shear_force, double shear_increment) {
    LinearContact c;
    c.normal_force = std::min(0.0, normal_stiffness * gap);
    const double slide_limit = friction * -c.normal_force;
    c.shear_force = c.normal_force < 0.0 ? previous_shear_force + shear_stiffness * shear_increment : 0.0;
    const bool sliding = std::abs(c.shear_force) > slide_limit;
    if (sliding) c.shear_force = std::copysign(slide_limit, c.shear_force);
    c.normal_tangent = c.normal_force < 0.0 ? normal_stiffness : 0.0;
    c.shear_tangent = c.normal_force < 0.0 && !sliding ? shear_stiffness : 0.0;
    // Sliding, F_s = ±μ (−k_n gap): the shear follows the normal spring.
    if (sliding && c.normal_force < 0.0) c.shear_normal_tangent = -std::copysign(friction * normal_stiffness, c.shear_force);
    return c;
}

ParallelBondUpdate update_parallel_bond(const ParallelBondParams& p, const BondSection& section, const ParallelBondState& previous,
                                        const PairMotion& motion) {
    ParallelBondUpdate u;
    ParallelBondState& s = u.state;
    s = previous;
    const LinearContact contact = update_linear_contact(section.normal_stiffness, section.shear_stiffness, p.friction, motion.gap,
                                                        s.contact_shear, motion.shear_increment);
    s.contact_shear = contact.shear_force;
    u.normal_tangent = contact.normal_tangent;
    u.shear_tangent = contact.shear_tangent;
    u.shear_normal_tangent = contact.shear_normal_tangent;
    if (is_bonded(s.mode)) {
        s.bond_normal += section.bond_normal_stiffness * section.area * motion.normal_increment;
        s.bond_shear += section.bond_shear_stiffness * section.area * motion.shear_increment;
        s.bond_moment += section.bond_normal_stiffness * section.inertia * motion.rotation_increment;
        const BondStress stress = bond_stress(section, s);
        const bool tension = stress.tensile >= section.tensile_strength;
        if (tension || stress.shear >= section.shear_strength) {
            s.mode = tension ? ContactMode::broken_tension : ContactMode::broken_shear;
            u.events |= tension ? event_broken_tension : event_broken_shear;
            s.bond_normal = s.bond_shear = s.bond_moment = 0.0;
        } else {
            u.normal_tangent += section.bond_normal_stiffness * section.area;
            u.shear_tangent += section.bond_shear_stiffness * section.area;
            u.rotation_tangent = section.bond_normal_stiffness * section.inertia;
        }
    }
    s.history |= u.events;
    u.normal_force = contact.normal_force + s.bond_normal;
    u.shear_force = s.contact_shear + s.bond_shear;
    u.moment = s.bond_moment;
    return u;
}

}  // namespace rockdem::sim
