// A packing run's files (architecture.md, "Contracts"): curve.csv, cracks.csv, result.json,
// preset.json and the plots.
#pragma once

#include "workbench/run/assembly_curve.h"
#include "workbench/run/run_summary.h"
#include "workbench/preset/scenario.h"

#include <filesystem>
#include <string>

namespace rockdem::workbench {

// cracks.csv: every break of every configuration.
std::string cracks_csv(const AssemblyRun& run);
std::string assembly_curve_csv(const AssemblyRun& run);
// result.json: what the run measured (summary) and the run's details.
std::string assembly_result_json(const Scenario& scenario, const AssemblyRun& run, const RunSummary& summary);
// Writes curve.csv, curve.png, preset.json and result.json; returns what the run measured.
// A run that went non-finite is reported (throws) after what it recorded is written.
RunSummary write_assembly_outputs(const Scenario& scenario, const AssemblyRun& run, const std::filesystem::path& folder);

}  // namespace rockdem::workbench
