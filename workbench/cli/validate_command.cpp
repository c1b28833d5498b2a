// rockdem validate: a preset checked as a run would check it, without running it.
#include "workbench/cli/commands.h"

#include "workbench/preset/parameters.h"
#include "workbench/preset/scenario.h"
#include "workbench/preset/scenario_reader.h"

#include <iostream>

namespace rockdem::workbench {

int validate_command(const ValidateOptions& options) {
    const Scenario scenario = load_scenario(options.preset, parse_assignments(options.overrides, "--set"));
    std::cout << options.preset << ": valid (" << scenario.name << ")\n";
    for (const std::string& warning : scenario.warnings) std::cerr << "rockdem: warning: " << options.preset << ": " << warning << "\n";
    return 0;
}

}  // namespace rockdem::workbench
