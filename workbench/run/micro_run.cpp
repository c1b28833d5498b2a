#include "workbench/run/micro_run.h"

#include "workbench/preset/scenario_reader.h"

#include <algorithm>
#include <chrono>

namespace rockdem::workbench {

namespace {

sim::CurveMetrics measure(const std::vector<sim::MicroRow>& rows, double sign) {
    std::vector<double> strain, stress;
    strain.reserve(rows.size());
    stress.reserve(rows.size());
    for (const sim::MicroRow& r : rows) {
        strain.push_back(sign * r.strain);
        stress.push_back(sign * r.stress);
    }
    return sim::measure_curve(strain, stress);
}

const sim::PlasticFunction& loading_branch(const Scenario& s) {
    const sim::ContactParams& p = s.material.contact;
    switch (s.test.protocol.kind) {
    case sim::MicroTestKind::compression: return p.compression;
    case sim::MicroTestKind::shear: return p.shear;
    default: return p.tension;
    }
}

double loading_alpha(const Scenario& s, const sim::MicroRow& r) {
    switch (s.test.protocol.kind) {
    case sim::MicroTestKind::compression: return r.alpha_compression;
    case sim::MicroTestKind::shear: return r.alpha_shear;
    default: return r.alpha_tension;
    }
}

constexpr int surface_parameter_points = 41;
constexpr int surface_alpha_points = 101;

}  // namespace

MicroRun run_micro(const Scenario& scenario) {
    const auto start = std::chrono::steady_clock::now();
    MicroRun run;
    sim::MicroSpecimen specimen;
    specimen.radius_i = specimen.radius_j = scenario.specimen.radius;
    specimen.thickness = scenario.specimen.thickness;
    const bool shear = scenario.test.protocol.kind == sim::MicroTestKind::shear;
    const std::vector<double> pressures = shear ? scenario.test.normal_stresses : std::vector<double>{0.0};
    for (double p : pressures) {
        sim::MicroProtocol protocol = scenario.test.protocol;
        protocol.normal_stress = p;
        MicroCurve curve;
        curve.normal_stress = p;
        curve.rows = sim::run_micromodel(scenario.material.contact, specimen, protocol);
        curve.metrics = measure(curve.rows, loading_sign(scenario));
        run.steps += curve.rows.back().step;
        run.curves.push_back(std::move(curve));
    }
    run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return run;
}

RunSummary summarize(const Scenario& scenario, const MicroRun& run) {
    RunSummary s;
    s.measures = curve_measures(run.curves.front().metrics);
    if (run.curves.size() > 1)
        for (const MicroCurve& c : run.curves) s.shear_curves.push_back({c.normal_stress, curve_measures(c.metrics)});
    s.steps = run.steps;
    s.wall_time_s = run.wall_time_s;
    check_targets_and_provenance(s, scenario, 1);
    return s;
}

SurfaceGrid surface_grid(const Scenario& base, const Family& family, const std::vector<MicroRun>& runs) {
    SurfaceGrid g;
    double alpha_max = 0.0;
    for (const MicroRun& run : runs) alpha_max = std::max(alpha_max, loading_alpha(base, run.curves.front().rows.back()));
    if (alpha_max <= 0.0) alpha_max = 1e-3;
    for (int i = 0; i < surface_alpha_points; ++i) g.alpha.push_back(alpha_max * i / (surface_alpha_points - 1));
    const FamilyMember& first = family.members.front();
    const FamilyMember& last = family.members.back();
    for (const auto& [path, value] : first.values) g.paths.push_back(path);
    for (int k = 0; k < surface_parameter_points; ++k) {
        const double t = double(k) / (surface_parameter_points - 1);
        FamilyMember point;
        std::vector<double> values;
        for (const auto& [path, a] : first.values) {
            const auto other = last.values.find(path);
            const double b = other == last.values.end() ? a : other->second;
            values.push_back(a + t * (b - a));
            point.values[path] = values.back();
        }
        g.parameters.push_back(values);
        const Scenario at = member_scenario(base, family, point);
        const sim::PlasticFunction& h = loading_branch(at);
        for (double alpha : g.alpha) g.h.push_back(sim::plastic_function(h, alpha));
    }
    return g;
}

}  // namespace rockdem::workbench
