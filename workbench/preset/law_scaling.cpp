#include "workbench/preset/law_scaling.h"

namespace rockdem::workbench {

std::vector<Assignment> scaled_contact_law(const Scenario& s, double modulus, double stress, double cutoff, const std::string& origin) {
    std::vector<Assignment> changes;
    const auto times = [&](const std::string& path, double factor) { changes.push_back({path, factor * *parameter(path, origin).value(s), origin}); };
    times("material.normal_modulus", modulus);
    times("material.tangential_modulus", modulus);
    times("material.cohesion", stress);
    times("material.normal_cutoff", cutoff);
    times("material.tangential_cutoff", cutoff);
    for (const std::string branch : {"material.tension", "material.compression", "material.shear"}) {
        if (branch != "material.shear") times(branch + ".strength", stress);
        times(branch + ".b1", stress);
        times(branch + ".b3", stress);
        times(branch + ".b2", modulus);
        times(branch + ".b4", modulus / stress);
    }
    return changes;
}

}  // namespace rockdem::workbench
