// The two-disk micromodel (paper §2.1, Fig. 1; model.md §2 and §5).
//
// Two disks and one contact element in a control volume of side L0 = 2R̄, driven
// kinematically: the relative displacement is prescribed, so the solution is exact and
// quasi-static (no dynamics). Control-volume stress and strain are σ = F/(L0 t), ε = g/L0.
#pragma once

#include "sim/law/contact_law.h"

#include <cstdint>
#include <vector>

namespace rockdem::sim {

struct MicroSpecimen {
    double radius_i = 0.5e-3;  // m
    double radius_j = 0.5e-3;  // m
    double thickness = 1.0;    // t, m (plane-strain slab)

    double harmonic_radius() const { return 2.0 * radius_i * radius_j / (radius_i + radius_j); }
    double control_length() const { return 2.0 * harmonic_radius(); }  // L0 = ℓ = w
};

enum class MicroTestKind { traction, compression, cyclic_traction, shear };

struct MicroProtocol {
    MicroTestKind kind = MicroTestKind::traction;
    double strain_increment = 1e-6;          // magnitude of one loading step
    double max_strain = 1e-2;                // magnitude at which the test ends
    std::vector<double> unload_at_strains;   // cyclic: unload to zero force at each, then reload
    double normal_stress = 0.0;              // shear: constant p (compression positive), Pa
    double stop_fraction = 0.0;              // end once past the peak and |σ| < stop_fraction × peak
};

// One recorded state. `strain` and `stress` are the loading-direction control-volume
// quantities (normal for traction/compression, tangential for shear), tension positive.
struct MicroRow {
    std::int64_t step = 0;
    double strain = 0.0;
    double stress = 0.0;      // Pa
    double normal_strain = 0.0;
    double normal_stress = 0.0;
    double tangential_strain = 0.0;
    double tangential_stress = 0.0;
    double normal_plastic_strain = 0.0;
    double tangential_plastic_strain = 0.0;
    double alpha_tension = 0.0, alpha_compression = 0.0, alpha_shear = 0.0;
    double tangent = 0.0;     // algorithmic tangent in the loading direction, Pa
    bool unstable = false;
    ContactMode mode = ContactMode::bonded;
    std::uint32_t events = event_none;
};

std::vector<MicroRow> run_micromodel(const ContactParams& params, const MicroSpecimen& specimen,
                                     const MicroProtocol& protocol);

}  // namespace rockdem::sim
