// The paper's contact parameter sets (model.md §4, tables 1–3) for tests, read from the
// bundled presets so that tests and presets cannot drift apart.
#pragma once

#include "workbench/scenario.h"

#include <string>

namespace rockdem::test {

inline std::string preset_path(const std::string& name) {
    return std::string(ROCKDEM_SOURCE_DIR) + "/presets/" + name + ".json";
}

inline workbench::Scenario preset(const std::string& name, const std::vector<std::string>& overrides = {}) {
    return workbench::load_scenario(preset_path(name), overrides);
}

inline sim::ContactParams kimachi() { return preset("kimachi-sandstone-micro-traction").material.contact; }
inline sim::ContactParams tako() { return preset("tako-sandstone-micro-traction").material.contact; }
inline sim::ContactParams akiyoshi() { return preset("akiyoshi-marble-micro-traction").material.contact; }

}  // namespace rockdem::test
