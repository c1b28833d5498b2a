#include "output_files.h"

#include <fstream>
#include <iostream>
#include <stdexcept>

namespace rockdem::workbench {

namespace fs = std::filesystem;

void write_file_atomically(const fs::path& path, const std::string& content) {
    const fs::path temporary = path.string() + ".tmp";
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("cannot write " + temporary.string());
        out.write(content.data(), std::streamsize(content.size()));
        out.flush();
        if (!out) throw std::runtime_error("cannot write " + temporary.string() + " (disk full?)");
    }
    fs::rename(temporary, path);
}

fs::path prepare_output_folder(const fs::path& requested, bool force) {
    const auto usable = [&](const fs::path& p) { return !fs::exists(p) || (fs::is_directory(p) && fs::is_empty(p)); };
    fs::path chosen = requested;
    if (!force && !usable(chosen)) {
        for (int suffix = 2;; ++suffix) {
            chosen = requested.string() + "-" + std::to_string(suffix);
            if (usable(chosen)) break;
        }
    }
    if (fs::exists(chosen) && !fs::is_directory(chosen))
        throw std::runtime_error(chosen.string() + " exists and is not a folder");
    fs::create_directories(chosen);
    return chosen;
}

fs::path output_folder(const std::string& out, const std::string& name, bool force) {
    const fs::path requested = out.empty() ? fs::path("out") / name : fs::path(out);
    const fs::path folder = prepare_output_folder(requested, force);
    if (folder != requested)
        std::cerr << "rockdem: " << requested.string() << " is not empty; writing to " << folder.string() << " instead (--force to reuse it)\n";
    return folder;
}

}  // namespace rockdem::workbench
