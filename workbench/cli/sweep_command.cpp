// rockdem sweep and rockdem study: grids of runs.
#include "workbench/cli/commands.h"

#include "workbench/system/output_files.h"
#include "workbench/preset/scenario.h"
#include "workbench/preset/scenario_reader.h"
#include "workbench/studies/study.h"
#include "workbench/studies/sweep.h"

#include <cstdio>
#include <iostream>

namespace rockdem::workbench {

namespace fs = std::filesystem;

int sweep_command(const SweepOptions& options) {
    std::vector<SweepAxis> axes;
    for (const std::string& vary : options.varies) axes.push_back(parse_vary(vary));
    const std::vector<Assignment> changes = parse_assignments(options.overrides, "--set");
    const Scenario base = load_scenario(options.preset, changes);
    const std::vector<SweepMember> members = sweep_members(options.preset, axes, changes);
    const fs::path folder = output_folder(options.out, base.name + "-sweep", options.force);
    const std::vector<MemberResult> results = run_sweep(base, axes, members, folder, options.quiet);
    std::cout << (options.quiet ? "" : "report: ") << (options.quiet ? folder : folder / "report.html").string() << "\n";
    std::size_t failed = 0;
    for (std::size_t m = 0; m < results.size(); ++m) {
        if (results[m].error.empty()) continue;
        std::cerr << "rockdem: member_" << m << " (" << members[m].label << ") failed: " << results[m].error << "\n";
        ++failed;
    }
    if (failed == 0) return 0;
    std::cerr << "rockdem: " << failed << " of " << results.size() << " members failed; the others are in " << folder.string() << "\n";
    return some_runs_failed;
}

int study_command(const StudyOptions& options) {
    const Study study = load_study(options.file, parse_assignments(options.overrides, "--set"));
    const auto members = study_members(study);  // every grid point validated before any work
    const fs::path folder = output_folder(options.out, study.name, options.force);
    const StudyResult result = run_study(study, members, folder, options.quiet);
    if (!options.quiet) {
        for (std::size_t k = 0; k < study.cases.size(); ++k) {
            const StudyPoint& p = result.points[k][result.shared];
            std::printf("  %-44s at the shared setting: E %+.1f %%, peak %+.1f %% (coordination %.3f)\n", study.cases[k].label.c_str(),
                        p.modulus_error_pct(), p.peak_error_pct(), p.coordination);
        }
    }
    std::cout << (options.quiet ? "" : "report: ") << (options.quiet ? folder : folder / "report.html").string() << "\n";
    return 0;
}
}  // namespace rockdem::workbench
