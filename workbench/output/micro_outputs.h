// A micromodel run's files (architecture.md, "Contracts"): curve.csv, result.json, preset.json,
// the plots and, for sensitivity families, their curves and H surfaces.
#pragma once

#include "workbench/run/micro_run.h"
#include "workbench/run/run_summary.h"
#include "workbench/preset/scenario.h"

#include <filesystem>
#include <string>

namespace rockdem::workbench {

// Curve rows as CSV (the `curve.csv` contract), keeping every `record_every`-th row plus
// the peak, every row with an event and the last row of each curve.
std::string micro_curve_csv(const Scenario& scenario, const MicroRun& run);

// result.json: what the run measured (summary), each curve's details, provenance and the preset that ran.
std::string micro_result_json(const Scenario& scenario, const MicroRun& run, const RunSummary& summary);


// Writes curve.csv, result.json, preset.json, the plots and key frames and, for sensitivity
// families, family_<name>.{csv,png} (a stress column per member) and surface_<name>.{csv,png}
// (H over α and the family's parameter) each. Returns what the run measured.
RunSummary write_micro_outputs(const Scenario& scenario, const MicroRun& run, const std::filesystem::path& folder);

}  // namespace rockdem::workbench
