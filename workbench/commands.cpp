#include "commands.h"

#include "micro_run.h"
#include "output_files.h"
#include "scenario.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sys/resource.h>

namespace rockdem::workbench {

namespace fs = std::filesystem;

namespace {

std::string mpa(double pa) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g MPa", pa / 1e6);
    return b;
}

void print_summary(const Scenario& s, const MicroRun& run) {
    for (const MicroCurve& c : run.curves) {
        const sim::CurveMetrics& m = c.metrics;
        std::cout << "  ";
        if (s.test.protocol.kind == sim::MicroTestKind::shear) std::cout << "p = " << mpa(c.normal_stress) << ": ";
        std::cout << "peak " << mpa(m.peak_stress) << " at strain " << m.strain_at_peak;
        if (m.young_modulus) std::cout << ", modulus " << *m.young_modulus / 1e9 << " GPa";
        if (m.drop_fraction) std::cout << ", sudden drop to " << *m.drop_fraction * 100.0 << " % of peak";
        std::cout << "\n";
    }
    const nlohmann::json result = nlohmann::json::parse(micro_result_json(s, run));
    for (const auto& [key, t] : result["targets"].items()) {
        if (!t["error_pct"].is_number()) continue;
        std::printf("  %-24s measured %-12.5g target %-12.5g error %+.2f %%\n", key.c_str(), t["measured"].get<double>(),
                    t["target"].get<double>(), t["error_pct"].get<double>());
    }
}

std::vector<fs::path> preset_files(const std::string& dir) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

double peak_rss_mb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace

int run_command(const RunOptions& options) {
    const Scenario scenario = load_scenario(options.preset, options.overrides);
    const fs::path requested = options.out.empty() ? fs::path("out") / scenario.name : fs::path(options.out);
    const fs::path folder = prepare_output_folder(requested, options.force);
    if (folder != requested) std::cerr << "rockdem: " << requested.string() << " is not empty; writing to " << folder.string() << " instead (--force to reuse it)\n";
    if (!options.quiet) std::cout << "running " << scenario.name << " (" << scenario.material.rock << ", " << scenario.test.kind << ")\n";
    const MicroRun run = run_micro(scenario);
    write_micro_outputs(scenario, run, folder);
    if (!options.quiet) print_summary(scenario, run);
    std::cout << (options.quiet ? "" : "results: ") << folder.string() << "\n";
    return 0;
}

int validate_command(const ValidateOptions& options) {
    const Scenario scenario = load_scenario(options.preset, options.overrides);
    std::cout << options.preset << ": valid (" << scenario.name << ")\n";
    return 0;
}

int presets_command(const PresetsOptions& options) {
    for (const fs::path& file : preset_files(options.dir)) {
        const Scenario s = load_scenario(file.string());
        std::printf("%-42s %s\n", s.name.c_str(), s.description.c_str());
    }
    return 0;
}

int bench_command(const BenchOptions& options) {
    for (const fs::path& file : preset_files(options.dir)) {
        const Scenario s = load_scenario(file.string());
        if (s.specimen.kind != "micromodel" || !s.test.families.empty()) continue;
        std::vector<double> times;
        MicroRun run;
        for (int k = 0; k < options.repeat; ++k) {
            run = run_micro(s);
            times.push_back(run.wall_time_s);
        }
        std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
        const double median = times[times.size() / 2];
        const double per_curve_us = median / double(run.curves.size()) * 1e6;
        const double rate = double(run.steps) / median;
        if (options.json) {
            const nlohmann::json line = {
                {"case", s.name}, {"disks", 2}, {"contacts", 1}, {"threads", 1}, {"steps", run.steps},
                {"curves", run.curves.size()}, {"repeat", options.repeat}, {"median_wall_s", median},
                {"us_per_curve", per_curve_us}, {"steps_per_s", rate}, {"contact_updates_per_s", rate},
                {"peak_rss_mb", peak_rss_mb()},
            };
            std::cout << line.dump() << "\n";
        } else {
            std::printf("%-40s %8lld steps  %9.1f us/curve  %.3g contact-updates/s (median of %d)\n", s.name.c_str(),
                        static_cast<long long>(run.steps), per_curve_us, rate, options.repeat);
        }
    }
    return 0;
}

}  // namespace rockdem::workbench
