#include "workbench/run/run_summary.h"

#include "workbench/system/formatting.h"
#include "workbench/system/version.h"

#include <algorithm>
#include <concepts>
#include <map>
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
    // A test whose contacts gave way at once ends "normally" at its max_strain: say so.
    if (const std::optional<double> peak = summary.measures.value("peak_stress_pa"); peak && *peak == 0.0)
        summary.warnings.push_back("the specimen carried no stress (peak 0 Pa) to the end of the test: its contacts gave way before "
                                   "the first recorded row (the strengths, against the stiffness?)");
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

// One list of fields per struct serves both directions: Save and Load below call fields()
// with const and non-const structs.
template <class T, class U>
concept Is = std::same_as<std::remove_const_t<T>, U>;

template <class A, Is<Measures> T>
void fields(A& a, T& m) {
    auto& c = m.curve;
    a(c.peak_stress, c.strain_at_peak, c.peak_index, c.young_modulus, c.drop_fraction, c.strain_after_drop, c.post_peak_slope,
      c.final_fraction, m.poisson_ratio, m.coordination_number, m.broken_tension, m.broken_shear, m.bonds_gained, m.bonds_lost);
}
template <class A, Is<Statistics> T>
void fields(A& a, T& s) { a(s.mean, s.deviation, s.min, s.max, s.count); }
template <class A, Is<FirstCrack> T>
void fields(A& a, T& c) { a(c.step, c.strain, c.x, c.y, c.lower_row, c.tension); }
template <class A, Is<TargetCheck> T>
void fields(A& a, T& t) { a(t.target, t.measured, t.error_pct); }
template <class A, Is<Provenance> T>
void fields(A& a, T& p) { a(p.rockdem_version, p.git_commit, p.preset_file, p.preset_hash, p.machine, p.threads); }
template <class A, Is<SolverComparison> T>
void fields(A& a, T& c) { a(c.solver, c.other, c.wall_time_s, c.wall_time_ratio, c.peak_stress_ratio, c.young_modulus_ratio, c.max_pre_peak_difference_pct); }
template <class A, Is<BranchMeasures> T>
void fields(A& a, T& b) { a(b.solver, b.peak_stress, b.final_fraction, b.max_difference_to_micromodel_pct, b.drop_fraction, b.broken_tension); }
template <class A, Is<PostPeakBranches> T>
void fields(A& a, T& p) { a(p.branches, p.micromodel_peak_stress, p.micromodel_drop_fraction); }
template <class A, Is<BiaxialMeasures> T>
void fields(A& a, T& b) {
    a(b.confining, b.peak_axial_stress, b.held_rms_to_peak_pct, b.held_rms_after_peak_pct, b.held_max_pct, b.volumetric_strain_at_peak,
      b.confinement_steps, b.confinement_axial_strain, b.confinement_lateral_strain, b.confinement_unbalanced_ratio, b.confinement_settled);
}
template <class A, Is<DiscCrack> T>
void fields(A& a, T& c) { a(c.step, c.distance_over_diameter, c.angle_from_loaded_diameter_deg, c.tension); }
template <class A, Is<BrazilianMeasures> T>
void fields(A& a, T& b) { a(b.diameter, b.strength, b.first_crack, b.first_tension_crack, b.peaked); }
template <class A, Is<CrackStatistics> T>
void fields(A& a, T& c) { a(c.tension, c.shear, c.bottom, c.band_height, c.bands, c.density, c.densest, c.densest_fraction); }
template <class A, Is<ShearCurve> T>
void fields(A& a, T& c) { a(c.normal_stress, c.measures); }
template <class A, Is<RunSummary> T>
void fields(A& a, T& s) {
    a(s.measures, s.configurations, s.statistics, s.shear_curves, s.first_crack, s.disks, s.contacts, s.steps, s.wall_time_s, s.time_step_s,
      s.targets, s.comparison, s.post_peak_branches, s.biaxial, s.cracks, s.brazilian, s.warnings, s.interrupted, s.resume_with, s.provenance);
}

namespace {

struct Save {
    sim::ByteWriter& out;
    template <class... T>
    void operator()(const T&... values) { (item(values), ...); }
    template <class T> requires std::is_arithmetic_v<T>
    void item(const T& v) { out.put(v); }
    void item(const std::string& text) { out.put(std::string_view(text)); }
    template <class T>
    void item(const std::optional<T>& v) {
        out.put(std::uint8_t(v.has_value()));
        if (v) item(*v);
    }
    template <class T>
    void item(const std::vector<T>& v) {
        out.put(std::uint64_t(v.size()));
        for (const T& x : v) item(x);
    }
    template <class V>
    void item(const std::map<std::string, V>& m) {
        out.put(std::uint64_t(m.size()));
        for (const auto& [key, value] : m) (*this)(key, value);
    }
    template <class T> requires std::is_class_v<T>
    void item(const T& s) { fields(*this, s); }
};

struct Load {
    sim::ByteReader& in;
    template <class... T>
    void operator()(T&... values) { (item(values), ...); }
    template <class T> requires std::is_arithmetic_v<T>
    void item(T& v) { in.get(v); }
    void item(std::string& text) { in.get(text); }
    template <class T>
    void item(std::optional<T>& v) {
        v.reset();
        if (in.get<std::uint8_t>()) item(v.emplace());
    }
    template <class T>
    void item(std::vector<T>& v) {
        v.resize(in.count(1));
        for (T& x : v) item(x);
    }
    template <class V>
    void item(std::map<std::string, V>& m) {
        for (std::size_t n = in.count(1); n > 0; --n) {
            std::string key;
            item(key);
            item(m[key]);
        }
    }
    template <class T> requires std::is_class_v<T>
    void item(T& s) { fields(*this, s); }
};

}  // namespace

std::string summary_bytes(const RunSummary& summary) {
    sim::ByteWriter out;
    Save{out}(summary);
    return out.bytes();
}

RunSummary summary_from_bytes(sim::ByteReader& in) {
    RunSummary summary;
    Load{in}(summary);
    return summary;
}

}  // namespace rockdem::workbench
