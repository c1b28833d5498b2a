// Output folders and files: a file appears complete or not at all (temporary name, then
// rename), and an existing folder is never silently overwritten.
#pragma once

#include <filesystem>
#include <string>

namespace rockdem::workbench {

// Writes `content` to `path` through `path.tmp` and a rename.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// `requested` if it does not exist or is empty (or `force`), else the first free
// `requested-2`, `requested-3`, … The folder is created.
std::filesystem::path prepare_output_folder(const std::filesystem::path& requested, bool force);

// The folder of a command's outputs: `out`, or out/<name> when `out` is empty, prepared as
// above; says on stderr when it had to pick another.
std::filesystem::path output_folder(const std::string& out, const std::string& name, bool force);

}  // namespace rockdem::workbench
