// The homogeneous change of a preset's contact law (paper §5, model.md §7): what the
// calibration's upscaling and the post-peak branches' micromodel apply to a preset.
#pragma once

#include "workbench/preset/parameters.h"
#include "workbench/preset/scenario.h"

#include <string>
#include <vector>

namespace rockdem::workbench {

// The homogeneous change of a contact law: stresses × `stress`, contact strains ×
// stress/modulus. Moduli and b2 × modulus; strengths, b1, b3 and cohesion × stress; b4 ×
// modulus/stress (the exponential's decay in the new strain, b5 kept, as in the paper's
// tables); the cut-offs × `cutoff`. The assignments that make this change to `s`'s material.
std::vector<Assignment> scaled_contact_law(const Scenario& s, double modulus, double stress, double cutoff, const std::string& origin);

}  // namespace rockdem::workbench
