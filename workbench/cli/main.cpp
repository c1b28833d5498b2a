// rockdem: the command-line workbench (architecture.md, "Contracts").
#include "workbench/cli/commands.h"
#include "workbench/studies/reproduce.h"
#include "workbench/live/session.h"
#include "workbench/system/version.h"
#ifdef ROCKDEM_MPI
#include "workbench/run/assembly_run.h"
#include "workbench/studies/sweep.h"
#include "workbench/system/mpi_cluster.h"
#endif

#include <CLI/CLI.hpp>

#include <iostream>
#include <malloc.h>
#include <optional>

namespace {

std::string version_text() {
    std::string text = std::string("rockdem ") + ROCKDEM_VERSION + " (commit " + ROCKDEM_GIT_COMMIT + ")\nMPI: ";
#ifdef ROCKDEM_MPI
    text += rockdem::workbench::mpi_library_version() +
            "; under mpirun or srun, sweep, study, calibrate --packing, reproduce and run of several configurations spread "
            "their runs over the ranks (docs/cluster.md)";
#else
    text += "not built in (no MPI when it was configured: apt-get install libopenmpi-dev, then rebuild); every run is in one process";
#endif
    return text;
}

}  // namespace

int main(int argc, char** argv) {
    // Frame-sized buffers (8 MB at 1920 × 1080) would otherwise be mmapped and returned on
    // every frame: ≈2,000 page faults each, doubling the PNG time (stack-notes.md). Larger
    // blocks, above the highest threshold glibc allows (32 MB), come from the heap too
    // (M_MMAP_MAX 0): the implicit solver's Krylov bases, multigrid levels and sparse products
    // at 200,000 disks (100–200 MB each, made and freed on every solve) were mmapped and
    // faulted in page by page each time, 10 % of its run in the kernel.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    using namespace rockdem::workbench;
#ifdef ROCKDEM_MPI
    // Under mpirun every rank but 0 only runs the tasks rank 0 hands out (distribute.h).
    std::optional<MpiCluster> cluster;
    if (launched_by_mpi()) {
        cluster.emplace(argc, argv, TaskTable{&configuration_task_kind, &member_task_kind});
        if (cluster->rank() != 0) return cluster->serve();
        install_cluster(&*cluster);
    }
#endif
    CLI::App app{"rockdem: rock as rigid disks bonded by elasto-plastic contact elements", "rockdem"};
    app.set_version_flag("--version", version_text());
    app.require_subcommand(1);

    RunOptions run;
    CLI::App* run_cmd = app.add_subcommand("run", "Run one preset: curve.csv, result.json, report.html, plots, frames");
    run_cmd->add_option("preset", run.preset, "Preset JSON file")->required();
    run_cmd->add_option("--out", run.out, "Output folder (default out/<preset name>)");
    run_cmd->add_option("--set", run.overrides, "Override a preset field: path.to.field=value (repeatable)");
    int threads = 0;
    run_cmd->add_option("--threads", threads, "threads (same as --set solver.threads=N)")->check(CLI::Range(1, 256));
    run_cmd->add_flag("--force", run.force, "Write into an existing non-empty folder");
    run_cmd->add_flag("--quiet", run.quiet, "Print only the output folder");
    run_cmd->add_option("--checkpoint-every", run.checkpoint_every,
                        "Write FOLDER/checkpoint.rdck every N steps (packings; one is written on Ctrl-C anyway)")
        ->check(CLI::Range(1LL, 1LL << 62));
    run_cmd->add_option("--stop-after-steps", run.stop_after_steps,
                        "Stop as if interrupted after N steps (all configurations): outputs so far and a checkpoint (a time-sliced run)")
        ->check(CLI::Range(1LL, 1LL << 62));

    ResumeOptions resume;
    CLI::App* resume_cmd = app.add_subcommand("resume", "Continue an interrupted run from its folder's checkpoint");
    resume_cmd->add_option("folder", resume.folder, "The run's output folder (holding checkpoint.rdck)")->required();
    resume_cmd->add_flag("--quiet", resume.quiet, "Print only the output folder");

    CalibrateOptions calibrate;
    CLI::App* calibrate_cmd = app.add_subcommand("calibrate", "Fit micromodel parameters (the parallel bond's on its packing) to laboratory targets, and upscale them to a packing");
    calibrate_cmd->add_option("preset", calibrate.preset, "Base micromodel preset, or a parallel bond's packing preset (traction or compression)")->required();
    calibrate_cmd->add_option("--target-curve", calibrate.target_curve, "CSV strain,stress_pa (tension positive)");
    calibrate_cmd->add_option("--target-metrics", calibrate.target_metrics, "JSON of result.json keys and values, with optional \"weights\"");
    calibrate_cmd->add_option("--free", calibrate.free,
                              "Preset paths to fit, comma-separated, each PATH or PATH=LOW:HIGH (default E_n and the loaded branch's "
                              "strength, b1, b2 and b4 where non-zero, started from the preset moved onto the data's modulus and peak; bounds x1/3..x3 of "
                              "the start for E_n and the strength, x1/10..x10 for b4, x0.5..x2 for the others)")->delimiter(',');
    calibrate_cmd->add_option("--optimizer", calibrate.optimizer,
                              "The local search: all (default: Nelder-Mead and NLopt's BOBYQA and Sbplx from the same start, the best kept), "
                              "nelder_mead, bobyqa or sbplx")
        ->check(CLI::IsMember({"all", "nelder_mead", "bobyqa", "sbplx"}));
    calibrate_cmd->add_option("--max-runs", calibrate.max_runs,
                              "Runs of the model per search (default 4000 of a micromodel, 300 of a parallel bond's packing)")
        ->check(CLI::PositiveNumber);
    calibrate_cmd->add_option("--packing", calibrate.packing,
                              "square (exact conversion, model.md §7) | hexagonal | irregular | random (scaling study, "
                              "conversion, check and correction on Configuration O of that kind)");
    calibrate_cmd->add_option("--packing-set", calibrate.packing_overrides, "Override a field of the packing's preset: path=value");
    calibrate_cmd->add_option("--out", calibrate.out, "Output folder (default out/<preset name>-calibration)");
    calibrate_cmd->add_option("--set", calibrate.overrides, "Override a field of the base preset: path=value");
    calibrate_cmd->add_flag("--force", calibrate.force, "Write into an existing non-empty folder");
    calibrate_cmd->add_flag("--quiet", calibrate.quiet, "Print only the output folder");

    SweepOptions sweep;
    CLI::App* sweep_cmd = app.add_subcommand("sweep", "Run a family of a preset over a grid of parameter values");
    sweep_cmd->add_option("preset", sweep.preset, "Preset JSON file")->required();
    sweep_cmd->add_option("--vary", sweep.varies, "PATH=V1,V2,… (repeatable: a grid)")->required();
    sweep_cmd->add_option("--out", sweep.out, "Output folder (default out/<preset name>-sweep)");
    sweep_cmd->add_option("--set", sweep.overrides, "Override a preset field for every member: path=value");
    sweep_cmd->add_flag("--force", sweep.force, "Write into an existing non-empty folder");
    sweep_cmd->add_flag("--quiet", sweep.quiet, "Print only the output folder");

    StudyOptions study;
    CLI::App* study_cmd = app.add_subcommand("study", "Run several presets over one grid against their laboratory targets (e.g. presets/studies/)");
    study_cmd->add_option("file", study.file, "Study JSON file")->required();
    study_cmd->add_option("--out", study.out, "Output folder (default out/<study name>)");
    study_cmd->add_option("--set", study.overrides, "Override a preset field for every run: path=value");
    study_cmd->add_flag("--force", study.force, "Write into an existing non-empty folder");
    study_cmd->add_flag("--quiet", study.quiet, "Print only the output folder");

    ReproduceOptions reproduce;
    CLI::App* reproduce_cmd = app.add_subcommand("reproduce", "Rerun every experiment of the paper and judge each of its checkable statements, in one report");
    reproduce_cmd->add_option("--out", reproduce.out, "Output folder")->capture_default_str();
    reproduce_cmd->add_flag("--quick", reproduce.quick, "Two configurations per irregular packing and a smaller scaling study (the test suite's)");
    reproduce_cmd->add_option("--threads", reproduce.threads, "Threads per packing run (default: every core; results do not depend on it)")
        ->check(CLI::Range(1, 256));
    reproduce_cmd->add_flag("--force", reproduce.force, "Write into an existing non-empty folder");
    reproduce_cmd->add_flag("--quiet", reproduce.quiet, "No progress lines");
    reproduce_cmd->add_flag("--list", reproduce.list, "Print the statements judged, as a Markdown table, and run nothing");

    WorkbenchOptions session;
    CLI::App* session_cmd = app.add_subcommand("workbench", "Interactive session: one command per line, a frame after each");
    session_cmd->add_option("preset", session.preset, "Preset JSON file to load first");
    session_cmd->add_option("--script", session.script, "Read the commands from this file instead of the terminal");
    session_cmd->add_option("--frames", session.frames, "Folder for the frames")->capture_default_str();

    ServeOptions serve;
    CLI::App* serve_cmd = app.add_subcommand("serve", "The workbench live in a browser: ImGui drawn offscreen, driven by the page (docs/serve.md)");
    serve_cmd->add_option("preset", serve.preset, "Packing preset to load first (default: Kimachi, Configuration O)");
    serve_cmd->add_option("--port", serve.port, "TCP port")->check(CLI::Range(1, 65535))->capture_default_str();
    serve_cmd->add_option("--bind", serve.bind, "Address to listen on (anything but loopback is warned about)")->capture_default_str();
    serve_cmd->add_option("--out", serve.out, "Folder for snapshots and written outputs")->capture_default_str();

    ValidateOptions validate;
    CLI::App* validate_cmd = app.add_subcommand("validate", "Check a preset without running it");
    validate_cmd->add_option("preset", validate.preset, "Preset JSON file")->required();
    validate_cmd->add_option("--set", validate.overrides, "Override a preset field: path.to.field=value");

    PresetsOptions presets;
    CLI::App* presets_cmd = app.add_subcommand("presets", "List the bundled presets");
    presets_cmd->add_option("--dir", presets.dir, "Folder of presets")->capture_default_str();

    ParametersOptions parameters;
    CLI::App* parameters_cmd = app.add_subcommand("parameters", "List the preset fields --set, --vary and --free take: type, unit, range, help");
    parameters_cmd->add_option("prefix", parameters.prefix, "Only the paths that start with this, e.g. material.tension");
    parameters_cmd->add_option("--preset", parameters.preset, "Also show each number's value in this preset");
    parameters_cmd->add_flag("--markdown", parameters.markdown, "A Markdown table (as in presets/README.md)");

    BenchOptions bench;
    CLI::App* bench_cmd = app.add_subcommand("bench", "Measure speed: micromodel curves and assembly steps per second, memory");
    bench_cmd->add_flag("--json", bench.json, "One JSON object per line, one per case");
    bench_cmd->add_flag("--quick", bench.quick, "Small cases only, few steps");
    bench_cmd->add_option("--case", bench.only, "Only the cases whose name contains this text, e.g. irregular (repeatable)");
    bench_cmd->add_flag("--list", bench.list, "List the case names and run nothing");
    bench_cmd->add_option("--compare", bench.compare, "An earlier `rockdem bench --json` output: each case's rate against it");
    bench_cmd->add_option("--repeat", bench.repeat, "Repetitions per case (the median is reported)")
        ->check(CLI::Range(1, 100000))->capture_default_str();
    bench_cmd->add_option("--dir", bench.dir, "Folder of presets")->capture_default_str();

    if (argc == 1) {  // no arguments: a short usage, not an error
        std::cout << app.help();
        return 0;
    }
    CLI11_PARSE(app, argc, argv);
    try {
        if (*run_cmd) {
            if (threads > 0) run.overrides.push_back("solver.threads=" + std::to_string(threads));
            return run_command(run);
        }
        if (*resume_cmd) return resume_command(resume);
        if (*sweep_cmd) return sweep_command(sweep);
        if (*study_cmd) return study_command(study);
        if (*calibrate_cmd) return calibrate_command(calibrate);
        if (*reproduce_cmd) return reproduce_command(reproduce);
        if (*session_cmd) return workbench_command(session);
        if (*serve_cmd) return serve_command(serve);
        if (*validate_cmd) return validate_command(validate);
        if (*presets_cmd) return presets_command(presets);
        if (*parameters_cmd) return parameters_command(parameters);
        if (*bench_cmd) return bench_command(bench);
    } catch (const std::exception& e) {
        std::cerr << "rockdem: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
