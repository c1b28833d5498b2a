#include "workbench/run/checkpoint.h"

#include "workbench/system/output_files.h"
#include "workbench/preset/preset_reader.h"
#include "sim/lab/run_state.h"
#include "workbench/system/version.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <stdexcept>

namespace rockdem::workbench {

namespace fs = std::filesystem;

namespace {

constexpr const char* magic = "RDMCKPT";
constexpr std::uint32_t format_version = 17;  // 2: TestState::still_since; 3: the state without the model; 4: frames' broken_by_step; 5: biaxial tests, cracks; 6: the implicit path's failed tries; 7: the frames hold no initial key state (written at the start) and the peak as a view state (no model); the search no pair list; 8: the implicit path's homogeneous softening; 9: its predictor's secant; 10: its anchors' chords and the next limit's softening; 11: its failed switches to opening control and polishes, the next limit's softening gone (only softening limits are landed on), the peak force; 12: the relaxation jumps' grip travel, the peak view's shown contact states only; 13: the parallel bond's states beside the contacts; 14: the genesis packings' figures; 15: the implicit solver's converged bond states; 16: its factored Jacobian; 17: the relaxation jumps its step limit cut

}  // namespace

void write_checkpoint(const fs::path& folder, const AssemblyCheckpoint& c) {
    sim::ByteWriter out;
    for (const std::string* text : {&c.rockdem_version, &c.git_commit, &c.preset_file, &c.document}) out.put(std::string_view(*text));
    out.put(c.checkpoint_every);
    out.put(c.configuration);
    out.put(std::uint64_t(c.done.size()));
    for (const AssemblyCurve& curve : c.done) write_curve(out, curve);
    sim::write(out, c.state);
    out.put(std::string_view(c.observer));
    write_file_atomically(folder / checkpoint_file_name, sim::seal(magic, format_version, out.bytes()));
}

AssemblyCheckpoint read_checkpoint(const fs::path& folder) {
    const fs::path file = folder / checkpoint_file_name;
    if (!fs::is_directory(folder)) throw std::runtime_error(folder.string() + ": no such folder (rockdem resume takes the folder of an interrupted run)");
    if (!fs::exists(file))
        throw std::runtime_error(file.string() + ": no checkpoint here (a run writes one with --checkpoint-every N or when interrupted; a finished run removes it)");
    AssemblyCheckpoint c;
    try {
        const std::string payload = sim::unseal(magic, format_version, read_text_file(file.string(), "the checkpoint"));
        sim::ByteReader in(payload);
        for (std::string* text : {&c.rockdem_version, &c.git_commit, &c.preset_file, &c.document}) in.get(*text);
        in.get(c.checkpoint_every);
        in.get(c.configuration);
        c.done.resize(in.count(1));
        for (AssemblyCurve& curve : c.done) curve = read_curve(in);
        sim::read(in, c.state);
        in.get(c.observer);
        if (!in.done()) throw sim::StateFileError("corrupted: bytes left over after the state");
        // A change the checksum does not see (the file sealed again) must not reach the JSON
        // library as text it cannot hold: it threw a raw type_error naming no file.
        const auto is_text = [](const std::string& text) {
            try {
                (void)nlohmann::json(text).dump();
                return true;
            } catch (const nlohmann::json::type_error&) {
                return false;
            }
        };
        for (const auto& [text, what] : {std::pair{&c.rockdem_version, "version"}, {&c.git_commit, "build"}, {&c.preset_file, "preset's name"},
                                         {&c.document, "preset"}})
            if (!is_text(*text)) throw sim::StateFileError(std::string("corrupted: its ") + what + " is not UTF-8 text");
        if (nlohmann::json::parse(c.document, nullptr, false).is_discarded()) throw sim::StateFileError("corrupted: its preset is not JSON");
    } catch (const sim::StateFileError& e) {
        throw std::runtime_error(file.string() + ": " + e.what() + "; it cannot be resumed");
    }
    if (c.rockdem_version != ROCKDEM_VERSION)
        throw std::runtime_error(file.string() + ": written by rockdem " + c.rockdem_version + ", this is rockdem " + ROCKDEM_VERSION +
                                 ": a run resumes only with the version that started it");
    if (c.git_commit != ROCKDEM_GIT_COMMIT)
        std::cerr << "rockdem: " << file.string() << " was written by build " << c.git_commit << ", this is " << ROCKDEM_GIT_COMMIT
                  << ": the resumed run may differ from an unbroken one\n";
    // Compared as JSON: the same preset reformatted (by an editor, json.tool) resumes.
    const fs::path preset = folder / "preset.json";
    if (!fs::exists(preset)) throw std::runtime_error(preset.string() + ": missing: a checkpoint resumes only beside the preset that wrote it");
    const nlohmann::json beside = nlohmann::json::parse(read_text_file(preset.string(), "the preset"), nullptr, false);
    if (beside.is_discarded()) throw std::runtime_error(preset.string() + ": not JSON: a checkpoint resumes only beside the preset that wrote it");
    if (beside != nlohmann::json::parse(c.document))
        throw std::runtime_error(file.string() + ": it was written by a run of another preset than " + preset.string() +
                                 " (or that file's values were changed): it cannot be resumed here");
    return c;
}

}  // namespace rockdem::workbench
