// rockdem run and rockdem resume: one preset into its folder, checkpointed, Ctrl-C handled.
#include "commands.h"

#include "assembly_run.h"
#include "checkpoint.h"
#include "interrupt.h"
#include "output_files.h"
#include "report_common.h"
#include "scenario.h"
#include "sweep.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace rockdem::workbench {

namespace fs = std::filesystem;

namespace {

std::string mpa(double pa) { return format_number(pa / 1e6, "%.4g MPa"); }

void print_measures(const nlohmann::json& r, const std::string& indent) {
    std::cout << indent << "peak " << mpa(r["peak_stress_pa"].get<double>()) << " at strain " << r["strain_at_peak"].get<double>();
    if (r["young_modulus_pa"].is_number()) std::cout << ", modulus " << r["young_modulus_pa"].get<double>() / 1e9 << " GPa";
    if (r.contains("poisson_ratio") && r["poisson_ratio"].is_number()) std::cout << ", Poisson " << r["poisson_ratio"].get<double>();
    if (r["post_peak_drop_fraction"].is_number())
        std::cout << ", sudden drop to " << r["post_peak_drop_fraction"].get<double>() * 100.0 << " % of peak";
    std::cout << "\n";
}

// A few lines from result.json: the measures, the first crack, the targets.
void print_summary(const std::string& result_text) {
    const nlohmann::json r = nlohmann::json::parse(result_text);
    if (r.contains("curves")) {
        for (const auto& c : r["curves"]) {
            std::cout << "  p = " << mpa(c["normal_stress_pa"].get<double>()) << ": ";
            print_measures(c, "");
        }
    } else {
        print_measures(r, "  ");
    }
    if (r.contains("first_crack") && r["first_crack"].is_object()) {
        const auto& c = r["first_crack"];
        std::printf("  first crack: in %s between rows %d and %d at strain %.4g; %lld contacts broken in tension, %lld in shear\n",
                    c["mode"].get<std::string>().c_str(), c["between_rows"][0].get<int>(), c["between_rows"][1].get<int>(),
                    c["strain"].get<double>(), r["broken_tension"].get<long long>(), r["broken_shear"].get<long long>());
    }
    if (r.contains("disks") && r["disks"].get<long long>() > 2)
        std::printf("  %lld disks, %lld contacts, %lld steps, %.3g s\n", r["disks"].get<long long>(),
                    r["contacts"].get<long long>(), r["steps"].get<long long>(), r["wall_time_s"].get<double>());
    for (const auto& [key, t] : r["targets"].items()) {
        if (!t["error_pct"].is_number()) continue;
        std::printf("  %-24s measured %-12.5g target %-12.5g error %+.2f %%\n", key.c_str(), t["measured"].get<double>(),
                    t["target"].get<double>(), t["error_pct"].get<double>());
    }
}

// Runs `scenario` into `folder` with checkpoints and Ctrl-C handled; 130 when interrupted by a
// signal (the shell's code for SIGINT), 0 otherwise.
int checkpointed_run(const Scenario& scenario, const fs::path& folder, bool quiet, const RunControl& control) {
    const InterruptHandlers handlers;
    const RunOutcome outcome = run_into(scenario, folder, quiet, control);
    if (!quiet) print_summary(outcome.result);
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
    if (!options.quiet)
        std::cout << "resuming " << scenario.name << " at step " << checkpoint.state.test.running.step << " of configuration "
                  << checkpoint.configuration << "\n";
    RunControl control;
    control.folder = folder;
    control.checkpoint_every = checkpoint.checkpoint_every;
    control.resume = &checkpoint;
    return checkpointed_run(scenario, folder, options.quiet, control);
}
}  // namespace rockdem::workbench
