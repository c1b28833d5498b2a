// Which contact law a run's contact elements follow, with its parameters: the paper's
// elasto-plastic law (contact_law.h) or Potyondy & Cundall's linear parallel bond
// (parallel_bond.h). A ContactParams converts to the paper's law, so code written for it reads
// the same.
#pragma once

#include "sim/law/contact_law.h"
#include "sim/law/nardin_law.h"
#include "sim/law/parallel_bond.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace rockdem::sim {

enum class LawKind : std::uint8_t { nardin, parallel_bond };

struct ContactChoice {
    ContactChoice(const ContactParams& paper) : nardin(paper) {}
    // The parallel bond, its strengths drawn per bond from `strength_seed` and the bond's index.
    ContactChoice(const ParallelBondParams& bond, std::uint64_t strength_seed)
        : kind(LawKind::parallel_bond), parallel_bond(bond), strength_seed(strength_seed) {}

    LawKind kind = LawKind::nardin;
    ContactParams nardin;
    ParallelBondParams parallel_bond;
    std::uint64_t strength_seed = 1;
};

// The modulus that sets a packing's stiffness, Pa (a scale for servo gains and ramps, not a
// result): E_n under the paper's law; E_c + Ē_c under the bond, which is k_n / t of an
// equal-radius pair with λ̄ = 1.
inline double stiffness_modulus(const ContactChoice& law) {
    return law.kind == LawKind::parallel_bond ? law.parallel_bond.contact_modulus + law.parallel_bond.bond_modulus : law.nardin.normal_modulus;
}

// Bond `contact`'s strengths, drawn from its own stream: the same for a bond whatever the
// thread count and whichever contacts come before it.
inline std::pair<double, double> bond_strengths(const ContactChoice& law, std::size_t contact) {
    Random random(law.strength_seed * 0x9e3779b97f4a7c15ull + contact);
    const double tensile = draw_strength(law.parallel_bond.tensile_strength, random);
    return {tensile, draw_strength(law.parallel_bond.shear_strength, random)};
}

// Calls f with the policy (law_step.h) of the law `kind`: the paper's with `paper`, the bond's
// with `bond` and its sections per contact. The one place a LawKind becomes its policy: adding a
// law is a line here.
template <class F>
decltype(auto) with_law_policy(LawKind kind, const ContactParams& paper, const ParallelBondParams& bond,
                               const std::vector<BondSection>& sections, double thickness, F&& f) {
    if (kind == LawKind::parallel_bond) return f(ParallelBondLaw{bond, sections, thickness});
    return f(NardinLaw{paper, thickness});
}

// What a solver holds of its contact law: the choice, the same law over the platens' friction
// for the disk–platen contacts, and under the parallel bond each contact's section (the solver
// makes them, make_bond_sections); with_law and with_platen_law hand each its policy. Both
// solvers derive from it.
class SolverLaw {
protected:
    SolverLaw(const ContactChoice& law, double platen_friction, double thickness)
        : law_(law), params_(law.nardin), wall_params_(law.nardin), platen_bond_params_(law.parallel_bond), thickness_(thickness) {
        wall_params_.friction = platen_friction;
        platen_bond_params_.friction = platen_friction;
    }
    template <class F>
    decltype(auto) with_law(F&& f) const {
        return with_law_policy(law_.kind, params_, law_.parallel_bond, sections_, thickness_, f);
    }
    template <class F>
    decltype(auto) with_platen_law(F&& f) const {
        return with_law_policy(law_.kind, wall_params_, platen_bond_params_, sections_, thickness_, f);
    }

    const ContactChoice law_;
    const ContactParams params_;  // the paper's law's (a copy: the contact loop reads it as before)
    ContactParams wall_params_;
    ParallelBondParams platen_bond_params_;
    std::vector<BondSection> sections_;
    double thickness_;
};

}  // namespace rockdem::sim
