#include "commands.h"

#include "assembly_run.h"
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
    std::string result;
    if (scenario.specimen.is_assembly()) {
        const AssemblyRun run = run_assembly(scenario);
        write_assembly_outputs(scenario, run, folder);
        result = assembly_result_json(scenario, run);
    } else {
        const MicroRun run = run_micro(scenario);
        write_micro_outputs(scenario, run, folder);
        result = micro_result_json(scenario, run);
    }
    if (!options.quiet) print_summary(result);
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
