// The bundled presets for the workbench tests, and the paper's contact parameter sets
// (sim_params.h, checked against the presets in scenario_test.cpp).
#pragma once

#include "workbench/run/assembly_run.h"
#include "workbench/preset/scenario.h"
#include "workbench/preset/scenario_reader.h"

#include "sim_params.h"

#include <string>

namespace rockdem::test {

inline std::string preset_path(const std::string& name) {
    return std::string(ROCKDEM_SOURCE_DIR) + "/presets/" + name + ".json";
}

inline workbench::Scenario preset(const std::string& name, const std::vector<std::string>& overrides = {}) {
    return workbench::load_scenario(preset_path(name), workbench::parse_assignments(overrides, "--set"));
}

// Elastic contacts (strengths and cut-offs out of reach) for the exact lattice results.
inline const std::vector<std::string> elastic_contacts = {
    "material.tension.strength=1e12", "material.compression.strength=1e12", "material.cohesion=1e12",
    "material.normal_cutoff=1",       "material.tangential_cutoff=1",       "test.max_strain=2e-4",
};

inline std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& more) {
    base.insert(base.end(), more.begin(), more.end());
    return base;
}

// The first (usually the only) configuration of an assembly run.
inline const workbench::AssemblyCurve& only(const workbench::AssemblyRun& run) { return run.configurations.front(); }


}  // namespace rockdem::test
