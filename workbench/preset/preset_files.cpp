#include "workbench/preset/preset_files.h"

#include <algorithm>
#include <cstdlib>

namespace rockdem::workbench {

namespace fs = std::filesystem;

std::string bundled_preset_dir() {
    const char* dir = std::getenv("ROCKDEM_PRESET_DIR");
    return dir && *dir ? dir : ROCKDEM_PRESET_DIR;
}

std::vector<fs::path> preset_files(const std::string& dir) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace rockdem::workbench
