// What a packing run measured, typed (run_summary.h): its configurations' measures and their
// statistics, the solver comparison, the post-peak branches, targets and provenance.
#pragma once

#include "workbench/run/assembly_curve.h"
#include "workbench/run/run_summary.h"

namespace rockdem::workbench {

RunSummary summarize(const Scenario& scenario, const AssemblyRun& run);

}  // namespace rockdem::workbench
