// Pieces every result file shares: number formatting, provenance, targets against measures.
#pragma once

#include "scenario.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace rockdem::workbench {

// The one number formatter: a printf format (%.12g: every digit that matters), −0 written as 0.
std::string format_number(double v, const char* format = "%.12g");
nlohmann::json optional_number(const std::optional<double>& v);

// Adds `targets` (target, measured, error_pct per key), `targets_source`, `provenance`
// (version, git commit, preset file and hash, threads, machine) and `preset` to `result`.
void add_targets_and_provenance(nlohmann::json& result, const Scenario& scenario, int threads);

}  // namespace rockdem::workbench
