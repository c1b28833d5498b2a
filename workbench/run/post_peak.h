// The two post-peak branches of a regular square packing (paper §6). The paper's 1,250-disk
// curves follow the micromodel "specially … for the softening branch" (fig. 15 ≈ fig. 11):
// the homogeneous equilibrium, in which every row softens together. A dynamic run localizes
// in one row instead. `output.post_peak_branches` draws both beside the micromodel of the
// packing's law taken back (model.md §7, reversed).
#pragma once

#include "workbench/preset/scenario.h"
#include "sim/lab/uniaxial_test.h"
#include "sim/lab/micromodel.h"

#include <vector>

namespace rockdem::workbench {

// The micromodel carrying the square packing's contact law taken back (strengths, b1, b3 and
// cohesion ÷ 2, b4 × 2, moduli and cut-offs kept), loaded as the packing to its max_strain.
std::vector<sim::MicroRow> micromodel_of_square_packing(const Scenario& packing);

// The preset run by the implicit solver on the branch it does not take (its configuration 0
// is the other branch).
Scenario other_post_peak_branch_scenario(const Scenario& packing);
const char* other_post_peak_branch_name(const Scenario& packing);

// max |σ(ε) − σ_micro(ε)| over the rows (the micromodel interpolated linearly in strain),
// over the micromodel's peak; all in the loading sense (`sign` turns the rows into it).
double max_difference_to_micromodel(const std::vector<sim::MacroRow>& rows, const std::vector<sim::MicroRow>& micro, double sign);

}  // namespace rockdem::workbench
