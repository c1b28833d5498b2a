// The bundled presets: the folder they are in (the build's ROCKDEM_PRESET_DIR) and its files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#ifndef ROCKDEM_PRESET_DIR
#define ROCKDEM_PRESET_DIR "presets"
#endif

namespace rockdem::workbench {

// The folder's preset files (*.json), sorted.
std::vector<std::filesystem::path> preset_files(const std::string& dir);

}  // namespace rockdem::workbench
