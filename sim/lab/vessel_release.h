// The last step of PFC's material genesis (Potyondy & Cundall 2004, §3.1): the bonded packing
// taken out of its vessel. The linear contacts still hold the vessel's σ_0 in their overlaps;
// freed, the packing expands a little until its bonds' tension balances them: the locked-in
// forces a bonded rock carries into its tests.
#pragma once

#include "sim/law/contact_choice.h"
#include "sim/model/assembly.h"
#include "sim/solvers/explicit/explicit_solver.h"

#include <cstdint>

namespace rockdem::sim {

constexpr std::int64_t vessel_release_max_steps = 200'000;

struct VesselRelease {
    std::int64_t steps = 0;
    // The mean stress (σ_xx + σ_yy)/2 the linear contacts and the bonds carry once released,
    // Pa over the packing's area `area` (compression positive): equal and opposite at equilibrium.
    double contact_stress = 0.0, bond_stress = 0.0;
    double unbalanced_ratio = 0.0;  // at the end
};

// Steps the packing, every disk free and no wall, until its mean unbalanced force is under 1 %
// of its mean contact force (at most `max_steps`); then stops the disks and takes their
// places as the model's initial ones. Under the paper's law the contacts are made at rest and
// nothing is locked in: no step is run.
VesselRelease release_from_vessel(Assembly& assembly, const ContactChoice& law, ExplicitSettings settings, double area,
                                  std::int64_t max_steps = vessel_release_max_steps);

}  // namespace rockdem::sim
