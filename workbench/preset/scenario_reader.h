// Reading a preset into a Scenario: the file or document with assignments from outside it
// applied, every field checked against its parameter's declaration (parameters.h) and the
// checks across fields made; a refusal names the file, the JSON path and what was expected.
#pragma once

#include "workbench/preset/parameters.h"
#include "workbench/preset/scenario.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace rockdem::workbench {

// Reads and validates a preset file with `assignments` applied (--set …).
Scenario load_scenario(const std::string& file, const std::vector<Assignment>& assignments = {});

// The same from JSON text, or a document, already in memory (`name` is used in messages only).
Scenario parse_scenario(const std::string& name, const std::string& text, const std::vector<Assignment>& assignments = {});
Scenario read_preset(const std::string& name, nlohmann::json document, const std::vector<Assignment>& assignments = {});

// `base` with `assignments` applied: each checked against the parameter registry, then the whole
// preset read again, so that what follows from the assigned fields (defaults, derived settings,
// checks across fields) follows. A refusal names the assignment's origin.
Scenario assigned(const Scenario& base, const std::vector<Assignment>& assignments);

// One member of a family of `base`: its values set, the families removed.
Scenario member_scenario(const Scenario& base, const Family& family, const FamilyMember& member);

}  // namespace rockdem::workbench
