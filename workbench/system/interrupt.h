// Ctrl-C and kill during a run (docs/architecture.md, "Interrupts"): the first SIGINT or
// SIGTERM asks the run to stop at its next step and write what it has (and a checkpoint);
// a second one exits at once, removing the file being written so that none is left half
// written (every output goes through a temporary name and a rename).
#pragma once

#include <filesystem>

namespace rockdem::workbench {

// Installs the handlers while it lives (one per command that runs a test).
class InterruptHandlers {
public:
    InterruptHandlers();
    ~InterruptHandlers();
    InterruptHandlers(const InterruptHandlers&) = delete;
    InterruptHandlers& operator=(const InterruptHandlers&) = delete;
};

bool interrupt_requested();

// The temporary file being written now (empty path: none), for the second signal to remove.
void set_file_in_progress(const std::filesystem::path& temporary);

}  // namespace rockdem::workbench
