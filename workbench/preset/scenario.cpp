#include "workbench/preset/scenario.h"


#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rockdem::workbench {

using nlohmann::json;

template <> const std::vector<std::string>& kind_names<SpecimenKind>() {
    static const std::vector<std::string> names = {"micromodel", "square", "hexagonal", "irregular", "random", "genesis"};
    return names;
}
template <> const std::vector<std::string>& kind_names<TestKind>() {
    static const std::vector<std::string> names = {"traction", "compression", "cyclic_traction", "shear", "biaxial", "brazilian", "excavation"};
    return names;
}
template <> const std::vector<std::string>& kind_names<SolverKind>() {
    static const std::vector<std::string> names = {"explicit", "implicit"};
    return names;
}
template <> const std::vector<std::string>& kind_names<Loading>() {
    static const std::vector<std::string> names = {"grips", "platens"};
    return names;
}
template <> const std::vector<std::string>& kind_names<Lateral>() {
    static const std::vector<std::string> names = {"free", "fixed"};
    return names;
}
template <> const std::vector<std::string>& kind_names<PostPeak>() {
    static const std::vector<std::string> names = {"localized", "homogeneous"};
    return names;
}
template <> const std::vector<std::string>& kind_names<sim::LawKind>() {
    static const std::vector<std::string> names = {"nardin", "parallel_bond"};
    return names;
}
template <> const std::vector<std::string>& kind_names<sim::Lattice>() {
    static const std::vector<std::string> names = {"square", "hexagonal"};
    return names;
}

bool compresses(TestKind kind) { return kind == TestKind::compression || kind == TestKind::biaxial || kind == TestKind::brazilian; }

double loading_sign(const Scenario& s) { return compresses(s.test.kind) ? -1.0 : 1.0; }

sim::SolverChoice solver_choice(const Scenario& s, bool other) {
    if ((s.solver.kind == SolverKind::implicit) != other) return s.solver.implicit_settings;
    return s.solver.explicit_settings;
}

sim::ContactChoice contact_choice(const Scenario& s, int configuration) {
    if (s.material.law == sim::LawKind::nardin) return s.material.contact;
    return {s.material.parallel_bond, s.specimen.perturbation.seed + std::uint64_t(configuration)};
}

const std::vector<std::string>& target_keys() {
    static const std::vector<std::string> keys = {
        "young_modulus_pa", "peak_stress_pa", "strain_at_peak", "post_peak_drop_fraction",
        "post_peak_slope_pa", "final_stress_fraction",
    };
    return keys;
}

std::optional<double> curve_metric(const sim::CurveMetrics& m, const std::string& key) {
    if (key == "young_modulus_pa") return m.young_modulus;
    if (key == "peak_stress_pa") return m.peak_stress;
    if (key == "strain_at_peak") return m.strain_at_peak;
    if (key == "post_peak_drop_fraction") return m.drop_fraction;
    if (key == "post_peak_slope_pa") return m.post_peak_slope;
    if (key == "final_stress_fraction") return m.final_fraction;
    return std::nullopt;
}

const std::vector<std::string>& shear_pressure_names() {
    static const std::vector<std::string> names = {"signed", "compression_only", "paper_sign", "magnitude"};
    return names;
}

sim::ShearPressure shear_pressure_reading(const std::string& name) {
    const auto& names = shear_pressure_names();
    return sim::ShearPressure(std::find(names.begin(), names.end(), name) - names.begin());
}

const std::string& shear_pressure_name(sim::ShearPressure reading) { return shear_pressure_names().at(std::size_t(reading)); }

}  // namespace rockdem::workbench
