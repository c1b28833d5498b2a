// rockdem run and rockdem resume: one preset into its folder, checkpointed, Ctrl-C handled.
#include "commands.h"

#include "assembly_run.h"
#include "checkpoint.h"
#include "interrupt.h"
#include "output_files.h"
#include "report_common.h"
#include "scenario.h"
#include "sweep.h"

#include <cstdio>
#include <iostream>

namespace rockdem::workbench {

namespace fs = std::filesystem;

namespace {

std::string mpa(double pa) { return format_number(pa / 1e6, "%.4g MPa"); }

void print_measures(const Measures& m, const std::string& indent) {
    const auto g = [](double v) { return format_number(v, "%.6g"); };  // the stream's default, −0 as 0
    std::cout << indent << "peak " << mpa(m.curve.peak_stress) << " at strain " << g(m.curve.strain_at_peak);
    if (m.curve.young_modulus) std::cout << ", modulus " << g(*m.curve.young_modulus / 1e9) << " GPa";
    if (m.poisson_ratio) std::cout << ", Poisson " << g(*m.poisson_ratio);
    if (m.curve.drop_fraction) std::cout << ", sudden drop to " << g(*m.curve.drop_fraction * 100.0) << " % of peak";
    std::cout << "\n";
}

// A few lines of what the run measured: the measures, the first crack, the targets.
void print_summary(const RunSummary& r) {
    for (const ShearCurve& c : r.shear_curves) {
        std::cout << "  p = " << mpa(c.normal_stress) << ": ";
        print_measures(c.measures, "");
    }
    if (r.shear_curves.empty()) print_measures(r.measures, "  ");
    if (const std::optional<FirstCrack>& c = r.first_crack)
        std::printf("  first crack: in %s between rows %d and %d at strain %.4g; %lld contacts broken in tension, %lld in shear\n",
                    c->tension ? "tension" : "shear", c->lower_row, c->lower_row + 1, c->strain, static_cast<long long>(*r.measures.broken_tension),
                    static_cast<long long>(*r.measures.broken_shear));
    if (r.disks > 2)
        std::printf("  %zu disks, %zu contacts, %lld steps, %.3g s\n", r.disks, r.contacts, static_cast<long long>(r.steps), r.wall_time_s);
    for (const auto& [key, t] : r.targets) {
        if (!t.error_pct) continue;
        std::printf("  %-24s measured %-12.5g target %-12.5g error %+.2f %%\n", key.c_str(), *t.measured + 0.0, t.target, *t.error_pct);
    }
}

// Runs `scenario` into `folder` with checkpoints and Ctrl-C handled; 130 when interrupted by a
// signal (the shell's code for SIGINT), 0 otherwise.
int checkpointed_run(const Scenario& scenario, const fs::path& folder, bool quiet, const RunControl& control) {
    const InterruptHandlers handlers;
    const RunOutcome outcome = run_into(scenario, folder, quiet, control);
    if (!quiet) print_summary(outcome.summary);
    if (outcome.interrupted)
        std::cerr << "rockdem: interrupted: the run so far is in " << folder.string() << "; rockdem resume " << folder.string()
                  << " continues it\n";
    std::cout << (quiet ? "" : "report: ") << (quiet ? folder : folder / "report.html").string() << "\n";
    return outcome.interrupted && interrupt_requested() ? 130 : 0;
}

}  // namespace

int run_command(const RunOptions& options) {
    const Scenario scenario = load_scenario(options.preset, parse_assignments(options.overrides, "--set"));
    if (!scenario.specimen.is_assembly() && (options.checkpoint_every > 0 || options.stop_after_steps > 0))
        throw std::runtime_error(options.preset + ": --checkpoint-every and --stop-after-steps are for packing runs; a micromodel "
                                 "(specimen.kind micromodel) runs in milliseconds");
    if (scenario.specimen.is_assembly()) check_packings(scenario);
    const fs::path folder = output_folder(options.out, scenario.name, options.force);
    if (!options.quiet) std::cout << "running " << scenario.name << " (" << scenario.material.rock << ", " << kind_name(scenario.test.kind) << ")\n";
    RunControl control;
    if (scenario.specimen.is_assembly()) control.folder = folder;
    control.checkpoint_every = options.checkpoint_every;
    control.stop_after_steps = options.stop_after_steps;
    return checkpointed_run(scenario, folder, options.quiet, control);
}

int resume_command(const ResumeOptions& options) {
    const fs::path folder = options.folder;
    const AssemblyCheckpoint checkpoint = read_checkpoint(folder);
    Scenario scenario = parse_scenario((folder / "preset.json").string(), checkpoint.document);
    scenario.file = checkpoint.preset_file;
    if (!options.quiet && checkpoint.configuration == scenario.specimen.configurations)
        std::cout << "resuming " << scenario.name << " after its configurations\n";
    else if (!options.quiet)
        std::cout << "resuming " << scenario.name << " at step " << checkpoint.state.test.running.step << " of configuration "
                  << checkpoint.configuration << "\n";
    RunControl control;
    control.folder = folder;
    control.checkpoint_every = checkpoint.checkpoint_every;
    control.resume = &checkpoint;
    return checkpointed_run(scenario, folder, options.quiet, control);
}
}  // namespace rockdem::workbench
