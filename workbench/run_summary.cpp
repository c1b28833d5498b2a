#include "run_summary.h"

#include "report_common.h"
#include "version.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace rockdem::workbench {

using nlohmann::json;

namespace {

std::optional<double> count(const std::optional<std::int64_t>& n) { return n ? std::optional<double>(double(*n)) : std::nullopt; }

// FNV-1a: a stable fingerprint of the preset text for the provenance record.
std::string preset_hash(const std::string& text) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    char buffer[17];
    std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
    return buffer;
}

}  // namespace

std::optional<double> Measures::value(const std::string& key) const {
    if (const std::optional<double> v = curve_metric(curve, key)) return v;
    if (key == "poisson_ratio") return poisson_ratio;
    if (key == "coordination_number") return coordination_number;
    if (key == "broken_tension") return count(broken_tension);
    if (key == "broken_shear") return count(broken_shear);
    return std::nullopt;
}

const std::vector<std::string>& statistics_keys() {
    static const std::vector<std::string> keys = {"young_modulus_pa", "peak_stress_pa", "strain_at_peak", "poisson_ratio", "coordination_number"};
    return keys;
}

Statistics statistics(const std::vector<double>& v) {
    Statistics s;
    s.count = v.size();
    if (v.empty()) return s;
    s.min = *std::min_element(v.begin(), v.end());
    s.max = *std::max_element(v.begin(), v.end());
    for (double x : v) s.mean += x;
    s.mean /= double(v.size());
    for (double x : v) s.deviation += (x - s.mean) * (x - s.mean);
    s.deviation = v.size() > 1 ? std::sqrt(s.deviation / double(v.size() - 1)) : 0.0;
    return s;
}

Measures curve_measures(const sim::CurveMetrics& metrics) {
    Measures m;
    m.curve = metrics;
    return m;
}

void check_targets_and_provenance(RunSummary& summary, const Scenario& scenario, int threads) {
    for (const auto& [key, target] : scenario.targets) {
        TargetCheck t{target, summary.measures.value(key), std::nullopt};
        if (t.measured && target != 0.0) t.error_pct = (*t.measured - target) / std::abs(target) * 100.0;
        summary.targets[key] = t;
    }
    summary.warnings = scenario.warnings;
    char host[256] = "unknown";
    gethostname(host, sizeof host - 1);
    summary.provenance = {ROCKDEM_VERSION, ROCKDEM_GIT_COMMIT, scenario.file, preset_hash(scenario.document_text()), host, threads};
}

json statistics_json(const Statistics& s) {
    return {{"mean", s.mean}, {"standard_deviation", s.deviation}, {"min", s.min}, {"max", s.max}, {"count", s.count}};
}

void add_targets_and_provenance(json& result, const RunSummary& summary, const Scenario& scenario) {
    json targets = json::object();
    for (const auto& [key, t] : summary.targets)
        targets[key] = {{"target", t.target}, {"measured", optional_number(t.measured)}, {"error_pct", optional_number(t.error_pct)}};
    result["targets"] = targets;
    result["targets_source"] = scenario.targets_source;
    result["warnings"] = summary.warnings;
    const Provenance& p = summary.provenance;
    result["provenance"] = {
        {"rockdem_version", p.rockdem_version}, {"git_commit", p.git_commit}, {"preset_file", p.preset_file},
        {"preset_hash", p.preset_hash},         {"threads", p.threads},        {"machine", p.machine},
    };
    result["preset"] = scenario.document;
}

}  // namespace rockdem::workbench
