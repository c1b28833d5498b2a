#include "workbench/output/micro_outputs.h"

#include "workbench/output/figures.h"
#include "workbench/system/formatting.h"
#include "workbench/system/output_files.h"
#include "workbench/preset/scenario_reader.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cstdio>

namespace rockdem::workbench {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const char* mode_name(sim::ContactMode mode) {
    switch (mode) {
    case sim::ContactMode::bonded: return "bonded";
    case sim::ContactMode::broken_tension: return "broken_tension";
    case sim::ContactMode::broken_shear: return "broken_shear";
    case sim::ContactMode::frictional: return "frictional";
    }
    return "?";
}

std::string event_names(std::uint32_t events) {
    static const std::pair<std::uint32_t, const char*> names[] = {
        {sim::event_yield_tension, "yield_tension"},         {sim::event_yield_compression, "yield_compression"},
        {sim::event_yield_shear, "yield_shear"},             {sim::event_softened_tension, "softened_tension"},
        {sim::event_softened_compression, "softened_compression"}, {sim::event_softened_shear, "softened_shear"},
        {sim::event_broken_tension, "broken_tension"},       {sim::event_broken_shear, "broken_shear"},
        {sim::event_reclosed, "reclosed"},                   {sim::event_sudden_drop, "sudden_drop"},
    };
    std::string out;
    for (const auto& [bit, name] : names)
        if (events & bit) {
            if (!out.empty()) out += '|';
            out += name;
        }
    return out;
}

json metrics_json(const sim::CurveMetrics& m) {
    return {
        {"young_modulus_pa", optional_number(m.young_modulus)},
        {"peak_stress_pa", m.peak_stress},
        {"strain_at_peak", m.strain_at_peak},
        {"post_peak_drop_fraction", optional_number(m.drop_fraction)},
        {"strain_after_drop", optional_number(m.strain_after_drop)},
        {"post_peak_slope_pa", optional_number(m.post_peak_slope)},
        {"final_stress_fraction", m.final_fraction},
    };
}

// The first row that has the event, if any.
const sim::MicroRow* first_with(const std::vector<sim::MicroRow>& rows, std::uint32_t event) {
    for (const sim::MicroRow& r : rows)
        if (r.events & event) return &r;
    return nullptr;
}

json curve_json(const Scenario& s, const MicroCurve& c) {
    json j = metrics_json(c.metrics);
    const std::uint32_t yield_events = sim::event_yield_tension | sim::event_yield_compression | sim::event_yield_shear;
    const std::uint32_t break_events = sim::event_broken_tension | sim::event_broken_shear;
    const sim::MicroRow* yield = first_with(c.rows, yield_events);
    const sim::MicroRow* broken = first_with(c.rows, break_events);
    // The elastic limit is the row before the first plastic step (steps are cut to land on it).
    const sim::MicroRow* limit = yield && yield != &c.rows.front() ? yield - 1 : nullptr;
    j["yield_strain"] = limit ? json(std::abs(limit->strain)) : json(nullptr);
    j["yield_stress_pa"] = limit ? json(std::abs(limit->stress)) : json(nullptr);
    j["broken"] = broken ? json(mode_name(broken->mode)) : json(nullptr);
    j["broken_at_strain"] = broken ? json(broken->strain) : json(nullptr);
    j["residual_fraction_before_break"] =
        broken && broken != &c.rows.front() && c.metrics.peak_stress > 0.0
            ? json(std::abs((broken - 1)->stress) / c.metrics.peak_stress) : json(nullptr);
    if (s.test.protocol.kind == sim::MicroTestKind::shear) {
        const sim::ContactParams& p = s.material.contact;
        j["normal_stress_pa"] = c.normal_stress;
        j["shear_limit_pa"] = sim::shear_limit(p, -c.normal_stress);  // ñ(p), p applied in compression
        j["coulomb_sliding_pa"] = p.friction * c.normal_stress;       // η p
        j["final_shear_stress_pa"] = std::abs(c.rows.back().stress);
    }
    return j;
}

std::string file_safe(const std::string& name) {
    std::string out;
    for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return out;
}

// The members' σ–ε curves side by side, tension positive (members share the base's strain steps).
std::string family_csv(const Family& family, const std::vector<MicroRun>& runs) {
    std::string csv = "strain";
    for (const FamilyMember& m : family.members) csv += ",\"" + m.label + "\"";
    csv += '\n';
    std::size_t longest = 0;
    for (std::size_t k = 1; k < runs.size(); ++k)
        if (runs[k].curves.front().rows.size() > runs[longest].curves.front().rows.size()) longest = k;
    const auto& grid = runs[longest].curves.front().rows;
    for (std::size_t i = 0; i < grid.size(); ++i) {
        csv += format_number(grid[i].strain);
        for (const MicroRun& run : runs) {
            const auto& rows = run.curves.front().rows;
            csv += ',' + (i < rows.size() ? format_number(rows[i].stress) : std::string());
        }
        csv += '\n';
    }
    return csv;
}

std::string surface_csv(const SurfaceGrid& g) {
    std::string csv;
    for (const std::string& path : g.paths) csv += path + ',';
    csv += "alpha,H_pa\n";
    for (std::size_t k = 0; k < g.parameters.size(); ++k) {
        std::string prefix;
        for (double v : g.parameters[k]) prefix += format_number(v) + ',';
        for (std::size_t i = 0; i < g.alpha.size(); ++i)
            csv += prefix + format_number(g.alpha[i]) + ',' + format_number(g.h[k * g.alpha.size() + i]) + '\n';
    }
    return csv;
}

}  // namespace

std::string micro_curve_csv(const Scenario& scenario, const MicroRun& run) {
    std::string csv =
        "step,time_s,strain,stress_pa,normal_strain,normal_stress_pa,tangential_strain,tangential_stress_pa,"
        "normal_plastic_strain,tangential_plastic_strain,alpha_tension,alpha_compression,alpha_shear,tangent_pa,"
        "unstable,mode,events,curve\n";
    const long long every = scenario.output.record_every;
    for (std::size_t c = 0; c < run.curves.size(); ++c) {
        const MicroCurve& curve = run.curves[c];
        double path = 0.0;  // accumulated strain path: time = path / strain rate
        for (std::size_t i = 0; i < curve.rows.size(); ++i) {
            const sim::MicroRow& r = curve.rows[i];
            if (i > 0) {
                const sim::MicroRow& q = curve.rows[i - 1];
                path += std::abs(r.normal_strain - q.normal_strain) + std::abs(r.tangential_strain - q.tangential_strain);
            }
            const bool keep = r.step % every == 0 || i == curve.metrics.peak_index || r.events != 0 ||
                              i + 1 == curve.rows.size();
            if (!keep) continue;
            csv += std::to_string(r.step) + ',' + format_number(path / scenario.test.strain_rate) + ',' + format_number(r.strain) +
                   ',' + format_number(r.stress) + ',' + format_number(r.normal_strain) + ',' + format_number(r.normal_stress) + ',' +
                   format_number(r.tangential_strain) + ',' + format_number(r.tangential_stress) + ',' +
                   format_number(r.normal_plastic_strain) + ',' + format_number(r.tangential_plastic_strain) + ',' +
                   format_number(r.alpha_tension) + ',' + format_number(r.alpha_compression) + ',' + format_number(r.alpha_shear) + ',' +
                   format_number(r.tangent) + ',' + (r.unstable ? "1" : "0") + ',' + mode_name(r.mode) + ',' +
                   event_names(r.events) + ',' + std::to_string(c) + '\n';
        }
    }
    return csv;
}

std::string micro_result_json(const Scenario& scenario, const MicroRun& run, const RunSummary& summary) {
    json result = curve_json(scenario, run.curves.front());
    result["name"] = scenario.name;
    result["rock"] = scenario.material.rock;
    result["test"] = kind_name(scenario.test.kind);
    result["specimen"] = kind_name(scenario.specimen.kind);
    result["disks"] = summary.disks;
    result["contacts"] = summary.contacts;
    result["steps"] = summary.steps;
    result["wall_time_s"] = summary.wall_time_s;
    if (run.curves.size() > 1) {
        json curves = json::array();
        for (const MicroCurve& c : run.curves) curves.push_back(curve_json(scenario, c));
        result["curves"] = curves;
    }
    add_targets_and_provenance(result, summary, scenario);
    return result.dump(2) + "\n";
}

RunSummary write_micro_outputs(const Scenario& scenario, const MicroRun& run, const fs::path& folder) {
    // Families first: result.json appears last, when everything else is complete.
    for (const Family& family : scenario.test.families) {
        std::vector<MicroRun> runs;
        for (const FamilyMember& member : family.members) runs.push_back(run_micro(member_scenario(scenario, family, member)));
        const std::string name = file_safe(family.name);
        write_file_atomically(folder / ("family_" + name + ".csv"), family_csv(family, runs));
        const SurfaceGrid grid = surface_grid(scenario, family, runs);
        write_file_atomically(folder / ("surface_" + name + ".csv"), surface_csv(grid));
        write_family_plots(scenario, family, runs, grid, folder, name);
    }
    write_micro_plots(scenario, run, folder);
    write_file_atomically(folder / "preset.json", scenario.document_text() + "\n");
    write_file_atomically(folder / "curve.csv", micro_curve_csv(scenario, run));
    RunSummary summary = summarize(scenario, run);
    write_file_atomically(folder / "result.json", micro_result_json(scenario, run, summary));
    return summary;
}

}  // namespace rockdem::workbench
