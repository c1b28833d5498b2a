// rockdem run and rockdem resume: one preset into its folder, checkpointed, Ctrl-C handled.
#include "workbench/cli/commands.h"

#include "workbench/run/assembly_run.h"
#include "workbench/run/checkpoint.h"
#include "workbench/studies/envelope.h"
#include "workbench/system/interrupt.h"
#include "workbench/system/output_files.h"
#include "workbench/system/formatting.h"
#include "workbench/preset/scenario.h"
#include "workbench/preset/scenario_reader.h"
#include "workbench/studies/sweep.h"
#include "workbench/output/run_folder.h"
#include "workbench/output/excavation_outputs.h"
#include "workbench/run/excavation_run.h"
#include "workbench/run/specimen.h"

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

// A biaxial family: every σ3 a run of its own, then the envelope over them.
int envelope_command(const RunOptions& options, const Scenario& scenario, const std::vector<Assignment>& changes) {
    if (options.checkpoint_every > 0 || options.stop_after_steps > 0)
        throw std::runtime_error(options.preset + ": --checkpoint-every and --stop-after-steps checkpoint one run; test.confining lists " +
                                 std::to_string(scenario.test.confining_stresses.size()) + " (set one value to checkpoint it)");
    const fs::path folder = output_folder(options.out, scenario.name, options.force);
    if (!options.quiet)
        std::cout << "running " << scenario.name << " (" << scenario.material.rock << ", biaxial at " << scenario.test.confining_stresses.size()
                  << " confining stresses)\n";
    const Envelope e = run_envelope(scenario, options.preset, changes, folder, options.quiet);
    if (!options.quiet) {
        for (const EnvelopePoint& p : e.points)
            std::cout << "  σ3 = " << mpa(p.confining) << ": peak σ1 " << mpa(p.peak_axial) << (p.peaked ? "" : " (no peak by max_strain)") << "\n";
        std::printf("  Mohr–Coulomb: cohesion %.4g MPa, friction angle %.3g°, RMS %.3g MPa\n", e.mohr_coulomb.cohesion / 1e6,
                    e.mohr_coulomb.friction_angle_deg, e.mohr_coulomb.rms / 1e6);
        if (e.hoek_brown)
            std::printf("  Hoek–Brown: σci %.4g MPa, m %.3g, s 1, RMS %.3g MPa\n", e.hoek_brown->sigma_ci / 1e6, e.hoek_brown->m, e.hoek_brown->rms / 1e6);
    }
    for (const std::string& warning : e.warnings) std::cerr << "rockdem: warning: " << scenario.name << ": " << warning << "\n";
    std::cout << (options.quiet ? "" : "report: ") << (options.quiet ? folder : folder / "report.html").string() << "\n";
    return e.failed > 0 ? some_runs_failed : 0;
}

// A boundary-value problem: the in-situ stress, the excavation, the opening's measures.
int excavation_command(const RunOptions& options, const Scenario& scenario) {
    if (options.checkpoint_every > 0 || options.stop_after_steps > 0)
        throw std::runtime_error(options.preset + ": --checkpoint-every and --stop-after-steps are for the laboratory tests; an excavation runs its stages whole");
    check_packings(scenario);  // a shape that holds no disk, an excavation that takes them all: refused before a file is written
    const fs::path folder = output_folder(options.out, scenario.name, options.force);
    if (!options.quiet) std::cout << "running " << scenario.name << " (" << scenario.material.rock << ", excavation)\n";
    ExcavationPictures pictures(scenario, folder);
    const ExcavationRun run = run_excavation_test(scenario, [&](const sim::Assembly& a, const std::string& name) { pictures.draw(a, name); });
    write_excavation_outputs(scenario, run, folder);
    if (!options.quiet) {
        const sim::StressSamples& m = run.installed;
        std::printf("  in-situ stress installed: σxx %s, σyy %s, σxy %s (mean of %zu circles; compression positive)\n", mpa(-m.mean.xx).c_str(),
                    mpa(-m.mean.yy).c_str(), mpa(-m.mean.xy).c_str(), m.samples);
        if (run.kirsch)
            std::printf("  hoop stress at the wall across σ1: %s; Kirsch %s over the same rings, 3σ1 − σ3 = %s\n", mpa(-run.kirsch->wall_hoop).c_str(),
                        mpa(-run.kirsch->band_kirsch).c_str(), mpa(-run.kirsch->wall_kirsch).c_str());
        std::printf("  %zu disks, %zu excavated, %lld steps, %.3g s; %s\n", run.disks_built, run.result.removed, static_cast<long long>(run.result.steps),
                    run.seconds, run.result.stopped_because.c_str());
    }
    std::cout << (options.quiet ? "" : "report: ") << (options.quiet ? folder : folder / "report.html").string() << "\n";
    return run.result.stopped_because == "done" ? 0 : some_runs_failed;
}

}  // namespace

int run_command(const RunOptions& options) {
    const std::vector<Assignment> changes = parse_assignments(options.overrides, "--set");
    const Scenario scenario = load_scenario(options.preset, changes);
    if (scenario.test.confining_stresses.size() > 1) return envelope_command(options, scenario, changes);
    if (scenario.test.kind == TestKind::excavation) return excavation_command(options, scenario);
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
