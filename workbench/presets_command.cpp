// rockdem validate and rockdem presets.
#include "commands.h"

#include "scenario.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace rockdem::workbench {

namespace fs = std::filesystem;

std::vector<fs::path> preset_files(const std::string& dir) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

int validate_command(const ValidateOptions& options) {
    const Scenario scenario = load_scenario(options.preset, options.overrides);
    std::cout << options.preset << ": valid (" << scenario.name << ")\n";
    return 0;
}

int presets_command(const PresetsOptions& options) {
    for (const fs::path& file : preset_files(options.dir)) {
        const Scenario s = load_scenario(file.string());
        std::printf("%-42s %s\n", s.name.c_str(), s.description.c_str());
    }
    return 0;
}
}  // namespace rockdem::workbench
