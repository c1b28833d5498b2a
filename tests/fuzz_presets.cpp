// A seeded mutation fuzzer over the bundled presets (issue 19). Two phases:
//  1. validation, in process: each case is a bundled preset mutated at the JSON level (a value
//     replaced or scaled, a key dropped, added or misspelt, a block made a scalar, any
//     registry path set) or at the byte level (bytes flipped, inserted, cut, the text
//     truncated, deep nesting). The reader must accept it or refuse it with a PresetError that
//     names the file and, unless the text is not JSON at all, the field.
//  2. runs: accepted JSON-level mutants, shrunk to a small strain and size, run by the rockdem
//     program in a child process under a time limit: exit 0, or 1 with a one-line reason. A run
//     that exits 0 without a warning must not be degenerate: a finite, non-zero peak stress,
//     not stopped by test.max_steps, and (explicit, not biaxial) within the steps its rate,
//     time step and max_strain allow: the estimate a run is refused on when it exceeds max_steps.
// Every case is written to OUT/current.json before it is tried, so a crash leaves it there;
// each failure is kept in OUT/failures/. Exit status 1 if any case failed.
#include "workbench/preset/parameters.h"
#include "workbench/preset/preset_reader.h"
#include "workbench/preset/scenario.h"
#include "workbench/preset/scenario_reader.h"

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace rockdem;

namespace {

struct Options {
    long cases = 2000, runs = 20;
    std::uint64_t seed = 1;
    fs::path out = "fuzz-out", presets = ROCKDEM_SOURCE_DIR "/presets", rockdem;
    int run_timeout_s = 60;
};

std::string read(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void write(const fs::path& file, const std::string& text) {
    std::ofstream(file, std::ios::binary) << text;
}

class Mutator {
public:
    explicit Mutator(std::uint64_t seed) : random_(seed) {}

    std::size_t below(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(random_); }

    // A value of any type, many of them at the edges of what a double or a preset holds.
    json value() {
        static const std::vector<json> palette = {
            0, -1, 1, 2.5, -0.0, 1e308, -1e308, 1e-308, 5e-324, 1e12, 1e-12, 1e200, -1e200, 9223372036854775807LL,
            -9223372036854775807LL, 1e19, 3, 50, 2000, 100000, true, false, nullptr, "", "x", "square", "implicit",
            "micromodel", "irregular", "compression", "shear", json::array(), json::array({1e6, 2e6}), json::array({-1}),
            json::object(), json::object({{"a", 1}}), std::string(5000, 'z')};
        return palette[below(palette.size())];
    }

    // Every leaf of a document, as JSON pointers.
    static void leaves(const json& node, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
        if (node.is_object() && !node.empty()) {
            for (const auto& [key, v] : node.items()) leaves(v, at / key, out);
        } else if (node.is_array() && !node.empty()) {
            for (std::size_t k = 0; k < node.size(); ++k) leaves(node[k], at / k, out);
        } else {
            out.push_back(at);
        }
    }

    static void objects(const json& node, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
        if (node.is_object()) out.push_back(at);
        if (node.is_structured())
            for (const auto& [key, v] : node.items()) objects(v, node.is_array() ? at / std::stoul(key) : at / key, out);
    }

    // One JSON-level mutation of `d`, in place.
    void mutate_json(json& d) {
        std::vector<json::json_pointer> leaf, object;
        leaves(d, json::json_pointer(), leaf);
        objects(d, json::json_pointer(), object);
        const json::json_pointer& at = leaf[below(leaf.size())];
        switch (below(9)) {
        case 0: d[at] = value(); break;
        case 1:
            if (d[at].is_number()) d[at] = d[at].get<double>() * std::pow(10.0, double(int(below(41)) - 20)) * (below(4) == 0 ? -1.0 : 1.0);
            else d[at] = value();
            break;
        case 2: {  // a key dropped
            const json::json_pointer& o = object[below(object.size())];
            if (!d[o].empty()) d[o].erase(std::next(d[o].begin(), std::ptrdiff_t(below(d[o].size()))).key());
            break;
        }
        case 3: d[object[below(object.size())]]["unknown_" + std::to_string(below(100))] = value(); break;
        case 4: {  // a key misspelt
            const json::json_pointer& o = object[below(object.size())];
            if (d[o].empty()) break;
            const std::string key = std::next(d[o].begin(), std::ptrdiff_t(below(d[o].size()))).key();
            std::string typo = key;
            typo[below(typo.size())] = char('a' + below(26));
            const json moved = d[o][key];
            d[o].erase(key);
            d[o][typo] = moved;
            break;
        }
        case 5: {  // a block made something else
            const json::json_pointer& o = object[below(object.size())];
            if (!o.empty()) d[o] = value();
            break;
        }
        case 6: set(d, any_parameter().path, value()); break;
        default: {  // a number at an edge of its physical range, or anywhere in it: accepted, extreme
            const workbench::Parameter& p = any_parameter();
            if (p.type != workbench::ParameterType::number && p.type != workbench::ParameterType::integer) break;
            const double low = p.range.min, high = p.range.max;
            if (!std::isfinite(low) || !std::isfinite(high)) break;
            double v = below(3) == 0 ? low : below(2) == 0 ? high : low + (high - low) * std::uniform_real_distribution<double>(0, 1)(random_);
            if (below(2) == 0 && low > 0.0) v = low * std::pow(high / low, std::uniform_real_distribution<double>(0, 1)(random_));  // log-uniform
            set(d, p.path, p.type == workbench::ParameterType::integer ? json(static_cast<long long>(std::llround(v))) : json(v));
        }
        }
    }

    const workbench::Parameter& any_parameter() {
        const std::vector<workbench::Parameter>& all = workbench::parameters();
        return all[below(all.size())];
    }

    // Sets a parameter whether the preset had it or not (its blocks made if missing).
    static void set(json& d, const std::string& path, const json& v) {
        std::string pointer = "/" + path;
        std::replace(pointer.begin(), pointer.end(), '.', '/');
        try {
            d[json::json_pointer(pointer)] = v;
        } catch (const json::exception&) {  // a parent that is not an object: leave it
        }
    }

    // One byte-level mutation of `text`.
    std::string mutate_bytes(std::string text) {
        switch (below(5)) {
        case 0: text[below(text.size())] = char(below(256)); break;
        case 1: text.insert(below(text.size() + 1), 1, "{}[]\",:0e-\\\x01\xff"[below(14)]); break;
        case 2: {
            const std::size_t from = below(text.size());
            text.erase(from, below(std::min<std::size_t>(64, text.size() - from) + 1));
            break;
        }
        case 3: text.resize(below(text.size())); break;
        default: {  // nesting, deep enough to exhaust a recursive parser's stack
            const std::size_t depth = std::size_t(1) << (4 + below(14));
            const std::size_t at = text.find(':', below(text.size()));
            if (at == std::string::npos) break;
            text.insert(at + 1, std::string(depth, '['));
        }
        }
        return text;
    }

private:
    std::mt19937_64 random_;
};

// A refusal must name the file and, unless the text is not JSON, the field.
bool names_file_and_field(const workbench::PresetError& e) {
    if (e.file().empty()) return false;
    if (!e.path().empty()) return true;
    const std::string& m = e.message();
    return m.rfind("not valid JSON", 0) == 0 || m.find("nested deeper than") != std::string::npos || m.rfind("line ", 0) == 0;
}

// A mutant shrunk so that it runs in well under a second: a small packing, a small strain; a
// laboratory curve named relative to the presets' folder named absolutely (the run is elsewhere).
json shrunk(json d, const fs::path& presets) {
    if (d.contains("output") && d["output"].is_object() && d["output"].contains("laboratory_curve") && d["output"]["laboratory_curve"].is_string()) {
        const fs::path curve = d["output"]["laboratory_curve"].get<std::string>();
        if (curve.is_relative()) d["output"]["laboratory_curve"] = (presets / curve).string();
    }
    const auto clamp = [&](const char* block, const char* key, double low, double high) {
        if (!d.contains(block) || !d[block].is_object() || !d[block].contains(key) || !d[block][key].is_number()) return;
        d[block][key] = std::clamp(d[block][key].get<double>(), low, high);
    };
    const bool micromodel = d["specimen"].value("kind", "") == "micromodel";
    if (micromodel) {
        clamp("test", "max_strain", 1e-9, 5e-3);
        if (d["test"].contains("strain_increment") && d["test"]["strain_increment"].is_number() && d["test"]["max_strain"].is_number())
            d["test"]["strain_increment"] = std::max(d["test"]["strain_increment"].get<double>(), d["test"]["max_strain"].get<double>() / 2e4);
    } else {
        for (const char* key : {"columns", "rows"})
            if (d["specimen"].contains(key) && d["specimen"][key].is_number_integer())
                d["specimen"][key] = std::clamp<long long>(d["specimen"][key].get<long long>(), 2, key[0] == 'c' ? 8 : 16);
        if (d["specimen"].contains("configurations")) d["specimen"]["configurations"] = 1;
        clamp("test", "max_strain", 1e-9, 3e-4);
        d["test"]["max_steps"] = 20000;
    }
    if (d.contains("output") && d["output"].is_object()) d["output"]["frames"] = 0;
    return d;
}

// Runs `argv` with a time limit; the exit status, or −signal, or 1000 on timeout. Stderr to `err`.
int run_child(const std::vector<std::string>& argv, const fs::path& err, int timeout_s) {
    std::fflush(stdout);  // or the child's freopen writes our buffer again
    const pid_t pid = fork();
    if (pid == 0) {
        std::freopen("/dev/null", "w", stdout);
        std::freopen(err.c_str(), "w", stderr);
        std::vector<char*> args;
        for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execv(args[0], args.data());
        _exit(127);
    }
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() - start > std::chrono::seconds(timeout_s)) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            return 1000;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Why a run that exited 0 is degenerate, or "" (see the header).
std::string degenerate(const fs::path& folder, const workbench::Scenario& scenario) {
    const json r = json::parse(read(folder / "result.json"));
    if (r.contains("warnings") && !r["warnings"].empty()) return "";  // said
    if (r.contains("peak_stress_pa")) {  // (a biaxial run's result is its envelope's)
        const json& peak = r["peak_stress_pa"];
        if (!peak.is_number() || !std::isfinite(peak.get<double>()) || peak.get<double>() == 0.0) return "peak stress " + peak.dump() + " without a warning";
    }
    if (r.value("stopped_because", "") == "max_steps") return "stopped on test.max_steps without a warning";
    const sim::UniaxialProtocol& p = scenario.test.uniaxial;
    if (scenario.specimen.is_assembly() && scenario.solver.kind == workbench::SolverKind::explicit_dem && scenario.test.kind != workbench::TestKind::biaxial) {
        const double estimate = p.max_strain / (p.strain_rate * r.value("time_step_s", 0.0)) + double(p.ramp_steps + p.stop_hold_steps + p.record_every);
        if (double(r.value("steps", 0)) > estimate)
            return std::to_string(r.value("steps", 0)) + " steps, past the estimate of " + std::to_string(std::llround(estimate));
    }
    return "";
}

Options parse(int argc, char** argv) {
    Options o;
    for (int k = 1; k + 1 < argc; k += 2) {
        const std::string flag = argv[k], v = argv[k + 1];
        if (flag == "--cases") o.cases = std::stol(v);
        else if (flag == "--runs") o.runs = std::stol(v);
        else if (flag == "--seed") o.seed = std::stoull(v);
        else if (flag == "--out") o.out = v;
        else if (flag == "--presets") o.presets = v;
        else if (flag == "--rockdem") o.rockdem = v;
        else if (flag == "--run-timeout") o.run_timeout_s = std::stoi(v);
        else throw std::invalid_argument("unknown option " + flag);
    }
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    const Options options = parse(argc, argv);
    fs::remove_all(options.out);
    fs::create_directories(options.out / "failures");
    std::vector<std::pair<fs::path, json>> presets;
    for (const auto& entry : fs::directory_iterator(options.presets))
        if (entry.path().extension() == ".json") presets.push_back({entry.path(), json::parse(read(entry.path()))});
    std::sort(presets.begin(), presets.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

    Mutator mutate(options.seed);
    long accepted = 0, refused = 0, failures = 0;
    std::vector<json> runnable;
    const auto fail = [&](const std::string& input, const std::string& why, const std::string& name) {
        ++failures;
        write(options.out / "failures" / (name + ".json"), input);
        write(options.out / "failures" / (name + ".txt"), why + "\n");
        std::cerr << "FAIL " << name << ": " << why.substr(0, 300) << "\n";
    };
    const auto start = std::chrono::steady_clock::now();
    // A case's file sits in the presets' folder (a relative laboratory_curve resolves as there).
    for (long k = 0; k < options.cases; ++k) {
        const auto& [file, document] = presets[std::size_t(k) % presets.size()];
        json d = document;
        const bool bytes = mutate.below(3) == 0;
        std::string text;
        if (bytes) {
            text = mutate.mutate_bytes(document.dump(2));
        } else {
            for (std::size_t n = 1 + mutate.below(3); n-- > 0;) mutate.mutate_json(d);
            text = d.dump(2, ' ', false, json::error_handler_t::replace);
        }
        write(options.out / "current.json", text);
        const std::string name = (file.parent_path() / ("fuzz-case-" + std::to_string(k) + ".json")).string();
        try {
            workbench::parse_scenario(name, text);
            ++accepted;
            if (!bytes) runnable.push_back(d);
        } catch (const workbench::PresetError& e) {
            ++refused;
            if (!names_file_and_field(e)) fail(text, std::string("a refusal without file and field: ") + e.what(), "validate-" + std::to_string(k));
        } catch (const std::exception& e) {
            fail(text, std::string("not a PresetError: ") + e.what(), "validate-" + std::to_string(k));
        }
    }
    const double validate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("validate: %ld cases in %.2f s (%.0f per s): %ld accepted, %ld refused with file and field, %ld failures\n", options.cases,
                validate_s, double(options.cases) / validate_s, accepted, refused, failures);

    if (options.runs > 0 && options.rockdem.empty()) throw std::invalid_argument("--runs needs --rockdem PATH");
    long ran = 0, run_refused = 0, failed_cleanly = 0, crashed = 0, hung = 0, degenerate_runs = 0;
    std::map<std::string, long> clean_reasons;  // the clean failures' messages, numbers left out
    const auto run_start = std::chrono::steady_clock::now();
    for (long k = 0; k < options.runs && !runnable.empty(); ++k) {
        const json d = shrunk(runnable[std::size_t(k) * runnable.size() / std::size_t(options.runs)], options.presets);
        const fs::path file = options.out / ("run-" + std::to_string(k) + ".json");
        const std::string name = "run-" + std::to_string(k);
        write(file, d.dump(2));
        write(options.out / "current.json", d.dump(2));
        const fs::path err = options.out / "stderr.txt", folder = options.out / "run";
        fs::remove_all(folder);
        const int status = run_child({options.rockdem.string(), "run", file.string(), "--out", folder.string(), "--force", "--quiet"},
                                     err, options.run_timeout_s);
        std::string message = read(err);
        const std::size_t last = message.find_last_not_of('\n');
        message = last == std::string::npos ? "" : message.substr(0, last + 1);
        const std::string last_line = message.substr(message.rfind('\n') == std::string::npos ? 0 : message.rfind('\n') + 1);
        if (status == 0) {
            ++ran;
            const std::string why = degenerate(folder, workbench::parse_scenario(file.string(), d.dump()));
            if (!why.empty()) {
                ++degenerate_runs;
                fail(d.dump(2), "degenerate: " + why, name);
            }
        } else if (status == 1 && last_line.rfind("rockdem: " + file.string() + ": ", 0) == 0) {
            ++run_refused;  // the preset's file and field named, before or during the run
        } else if (status == 1 && last_line.rfind("rockdem: ", 0) == 0) {
            ++failed_cleanly;
            ++clean_reasons[std::regex_replace(last_line.substr(0, 90), std::regex("[0-9][0-9.e+-]*"), "N")];
        } else if (status == 1000) {
            ++hung;
            fail(d.dump(2), "hang: no end within " + std::to_string(options.run_timeout_s) + " s", name);
        } else {
            ++crashed;
            fail(d.dump(2), "exit " + std::to_string(status) + (status < 0 ? " (a signal)" : "") + ": " + message, name);
        }
    }
    const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
    std::printf("run: %ld mutated presets in %.2f s: %ld ran (%ld of them degenerate), %ld refused naming the file and field, "
                "%ld failed cleanly with a one-line reason, %ld crashed, %ld hung; %ld failures in all\n",
                options.runs, run_s, ran, degenerate_runs, run_refused, failed_cleanly, crashed, hung, failures);
    std::vector<std::pair<long, std::string>> reasons;
    for (const auto& [reason, n] : clean_reasons) reasons.push_back({n, reason});
    std::sort(reasons.rbegin(), reasons.rend());
    for (std::size_t k = 0; k < std::min<std::size_t>(8, reasons.size()); ++k) std::printf("  failed cleanly %ld times: %s…\n", reasons[k].first, reasons[k].second.c_str());
    if (failures == 0) fs::remove(options.out / "current.json");
    return failures == 0 ? 0 : 1;
}
