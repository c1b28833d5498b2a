#include "workbench/preset/preset_files.h"

#include <algorithm>

namespace rockdem::workbench {

namespace fs = std::filesystem;

std::vector<fs::path> preset_files(const std::string& dir) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace rockdem::workbench
