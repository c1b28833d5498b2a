// The subcommands of `rockdem`, callable from tests as well as from main().
#pragma once

#include "workbench/preset/preset_files.h"
#include "workbench/studies/reproduce.h"

#include <filesystem>
#include <string>
#include <vector>


namespace rockdem::workbench {

struct RunOptions {
    std::string preset, out;
    std::vector<std::string> overrides;
    bool force = false, quiet = false;
    long long checkpoint_every = 0;  // steps (0: a checkpoint only when interrupted)
    long long stop_after_steps = 0;  // stop as if interrupted at this step (0: never)
};

struct ResumeOptions {
    std::string folder;
    bool quiet = false;
};

struct SweepOptions {
    std::string preset, out;
    std::vector<std::string> varies;     // PATH=V1,V2,… (a grid over all of them)
    std::vector<std::string> overrides;  // applied to every member
    bool force = false, quiet = false;
};

struct ValidateOptions {
    std::string preset;
    std::vector<std::string> overrides;
};

struct PresetsOptions {
    std::string dir = bundled_preset_dir();
};

struct ParametersOptions {
    std::string prefix;  // only the paths that start with this
    std::string preset;  // also each number's value in this preset
    bool markdown = false;  // a Markdown table (presets/README.md, "Ranges")
};

struct BenchOptions {
    bool json = false;
    bool quick = false;  // small cases only (for the test suite)
    int repeat = 21;
    std::vector<std::string> only;  // --case (repeatable): only the cases whose name contains one of these
    bool list = false;   // --list: the case names, and nothing run
    std::string compare; // --compare OLD.json: each case's rate against an earlier `bench --json` file
    std::string dir = bundled_preset_dir();
};

struct WorkbenchOptions {
    std::string preset, script, frames = "out/workbench";
};

struct ServeOptions {
    std::string preset;  // default: the bundled Kimachi Configuration O
    std::string bind = "127.0.0.1", out = "out/serve";
    int port = 8080;
};

// Each returns the process exit status; bad input throws (main prints it on one line).
inline constexpr int some_runs_failed = 4;  // a sweep whose other members completed
struct CalibrateOptions {
    std::string preset, target_curve, target_metrics, out, packing;
    std::vector<std::string> free;       // PATH or PATH=LOW:HIGH; default calibration.h's default_free_paths
    std::string optimizer = "all";       // optimizer_name() of one of calibration.h's Optimizer
    int max_runs = 0;                    // of the model per search; 0: 4000 for a micromodel, 300 for a packing
    std::vector<std::string> overrides;  // applied to the base preset
    std::vector<std::string> packing_overrides;  // applied to the packing's preset
    bool force = false, quiet = false;
};

struct StudyOptions {
    std::string file, out;
    std::vector<std::string> overrides;  // applied to every run after the study's own "set"
    bool force = false, quiet = false;
};


int run_command(const RunOptions& options);
int resume_command(const ResumeOptions& options);
int study_command(const StudyOptions& options);
int calibrate_command(const CalibrateOptions& options);
int sweep_command(const SweepOptions& options);
int validate_command(const ValidateOptions& options);
int presets_command(const PresetsOptions& options);
int parameters_command(const ParametersOptions& options);
int bench_command(const BenchOptions& options);
int serve_command(const ServeOptions& options);
int reproduce_command(const ReproduceOptions& options);
int workbench_command(const WorkbenchOptions& options);

}  // namespace rockdem::workbench
