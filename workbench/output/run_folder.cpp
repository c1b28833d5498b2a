#include "workbench/output/run_folder.h"

#include "workbench/output/assembly_outputs.h"
#include "workbench/output/figures.h"
#include "workbench/output/micro_outputs.h"
#include "workbench/output/report.h"
#include "workbench/run/checkpoint.h"
#include "workbench/run/specimen.h"
#include "workbench/run/micro_run.h"
#include "workbench/system/output_files.h"
#include "workbench/system/progress.h"

#include <iostream>

namespace rockdem::workbench {

namespace fs = std::filesystem;

RunOutcome run_into(const Scenario& scenario, const fs::path& folder, bool quiet, const RunControl& control) {
    require_laboratory_test(scenario, "a sweep, a study or the Python module's run");
    RunOutcome outcome;
    for (const std::string& warning : scenario.warnings) std::cerr << "rockdem: warning: " << scenario.file << ": " << warning << "\n";
    const double sign = loading_sign(scenario);
    const auto add_point = [&](render::Series& series, double strain, double stress) {
        series.x.push_back(sign * strain * 1e3);
        series.y.push_back(sign * stress / 1e6);
    };
    if (scenario.specimen.is_assembly()) {
        FrameRecorder frames(scenario, folder);
        Progress progress(scenario.name, scenario.test.uniaxial.max_strain, quiet);
        RunObserver observer;
        observer.record = [&](const sim::MacroRow& row, const sim::Assembly& assembly) {
            frames.record(row, assembly);
            progress.update(row.step, row.strain, row.stress, row.broken_tension + row.broken_shear);
            if (control.on_row) control.on_row(row);
        };
        observer.finish = [&](const sim::Assembly& assembly) {
            progress.finish();
            frames.finish(assembly);
        };
        observer.save = [&] { return frames.save(); };
        observer.restore = [&](const std::string& saved) { frames.restore(saved); };
        // A checkpoint is resumed only beside the preset that wrote it.
        if (!control.folder.empty()) write_file_atomically(folder / "preset.json", scenario.document_text() + "\n");
        const AssemblyRun run = run_assembly(scenario, observer, control);
        outcome.interrupted = run.interrupted;
        outcome.summary = write_assembly_outputs(scenario, run, folder);
        if (!run.interrupted && !control.folder.empty()) fs::remove(folder / checkpoint_file_name);
        for (const sim::MacroRow& r : run.configurations.front().result.rows) add_point(outcome.curve, r.strain, r.stress);
        if (!run.other_branch.empty())
            for (const sim::MacroRow& r : run.other_branch.front().result.rows) add_point(outcome.other_branch, r.strain, r.stress);
    } else {
        const MicroRun run = run_micro(scenario);
        outcome.summary = write_micro_outputs(scenario, run, folder);
        for (const sim::MicroRow& r : run.curves.front().rows) add_point(outcome.curve, r.strain, r.stress);
    }
    for (std::size_t k = scenario.warnings.size(); k < outcome.summary.warnings.size(); ++k)  // the run's own, after the preset's
        std::cerr << "rockdem: warning: " << scenario.file << ": " << outcome.summary.warnings[k] << "\n";
    // The report last: it shows the pictures that are there.
    std::vector<std::string> images;
    for (const char* name : {"curve.png", "post_peak.png", "cracks.png", "key_initial.png", "key_peak.png", "key_final.png", "animation.gif"})
        if (fs::exists(folder / name)) images.push_back(name);
    write_file_atomically(folder / "report.html", report_html(scenario, outcome.summary, images));
    return outcome;
}

}  // namespace rockdem::workbench
