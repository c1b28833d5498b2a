#include "sim/lab/vessel_release.h"

#include <cmath>
#include <stdexcept>

namespace rockdem::sim {

VesselRelease release_from_vessel(Assembly& assembly, const ContactChoice& law, ExplicitSettings settings, double area, std::int64_t max_steps) {
    VesselRelease release;
    if (law.kind != LawKind::parallel_bond) return release;
    if (!assembly.model.walls.empty()) throw std::invalid_argument("a packing is released from its vessel before its platens are placed");
    DiskModel& model = assembly.model.disks;
    const std::vector<DiskRole> roles = model.role;
    std::fill(model.role.begin(), model.role.end(), DiskRole::free);
    {
        ExplicitState run;
        ExplicitSolver solver(assembly.model, assembly.state, run, law, settings);
        for (; release.steps < max_steps; ++release.steps) {
            solver.step(0.0, 0.0);
            if (release.steps % 100 == 99) {
                release.unbalanced_ratio = unbalanced_force_ratio(assembly.model, assembly.state);
                if (release.unbalanced_ratio < 0.01) break;
            }
        }
    }
    model.role = roles;
    DiskMotion& d = assembly.state.disks;
    d.stop();
    model.x0 = d.x;
    model.y0 = d.y;
    const Contacts& c = assembly.state.contacts;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const double distance = std::hypot(d.x[c.j[k]] - d.x[c.i[k]], d.y[c.j[k]] - d.y[c.i[k]]);
        const double bond = c.bond_state[k].bond_normal;
        const double total = c.state[k].normal_stress * c.length[k] * assembly.model.thickness;
        // Σ F_n d / (2 A t), tension positive in the law: compression positive here.
        release.contact_stress -= (total - bond) * distance;
        release.bond_stress -= bond * distance;
    }
    release.contact_stress /= 2.0 * area * assembly.model.thickness;
    release.bond_stress /= 2.0 * area * assembly.model.thickness;
    return release;
}

}  // namespace rockdem::sim
