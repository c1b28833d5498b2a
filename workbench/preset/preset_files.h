// The bundled presets: the folder they are in and its files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#ifndef ROCKDEM_PRESET_DIR
#define ROCKDEM_PRESET_DIR "presets"
#endif

namespace rockdem::workbench {

// The environment's ROCKDEM_PRESET_DIR where it is set (an installed Python package points it
// at the presets it carries), else the build's (the source tree's presets/). The docs the
// reproduction copies are beside it, in ../docs.
std::string bundled_preset_dir();

// The folder's preset files (*.json), sorted.
std::vector<std::filesystem::path> preset_files(const std::string& dir);

}  // namespace rockdem::workbench
