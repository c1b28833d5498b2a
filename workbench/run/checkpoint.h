// Checkpoints of assembly runs (docs/architecture.md, "Checkpoints"): FOLDER/checkpoint.rdck,
// written atomically every --checkpoint-every steps and when a run is interrupted, read by
// `rockdem resume FOLDER`. A resumed run's curve.csv and result.json (wall times aside) are
// the bytes of the run that was never stopped.
#pragma once

#include "workbench/run/assembly_curve.h"
#include "sim/lab/run_state.h"
#include "sim/support/serialize.h"

#include <filesystem>
#include <string>
#include <vector>

namespace rockdem::workbench {

inline constexpr const char* checkpoint_file_name = "checkpoint.rdck";

struct AssemblyCheckpoint {
    std::string rockdem_version, git_commit;  // of the program that wrote it
    std::string preset_file;                  // where the preset came from (for provenance)
    std::string document;                     // the preset as it runs, overrides applied
    std::int64_t checkpoint_every = 0;        // the run's --checkpoint-every, kept on resume
    std::int32_t configuration = 0;           // the configuration in progress
    std::vector<AssemblyCurve> done;          // the configurations finished before it
    sim::RunState state;                      // of the configuration in progress
    std::string observer;                     // the frame recorder's state (configuration 0)
};

void write_checkpoint(const std::filesystem::path& folder, const AssemblyCheckpoint& checkpoint);
// Refuses (std::runtime_error naming the file) a missing, truncated, corrupted or
// other-version checkpoint, and one that another preset than folder/preset.json wrote.
AssemblyCheckpoint read_checkpoint(const std::filesystem::path& folder);

}  // namespace rockdem::workbench
