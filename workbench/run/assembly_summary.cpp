#include "workbench/run/assembly_summary.h"

#include "workbench/run/post_peak.h"
#include "workbench/system/formatting.h"

namespace rockdem::workbench {

namespace {

Measures configuration_measures(const AssemblyCurve& c) {
    Measures m = curve_measures(c.metrics);
    m.poisson_ratio = c.poisson_ratio;
    m.coordination_number = c.coordination;
    m.broken_tension = c.result.rows.back().broken_tension;
    m.broken_shear = c.result.rows.back().broken_shear;
    m.bonds_gained = std::int64_t(c.bonds.gained);
    m.bonds_lost = std::int64_t(c.bonds.lost);
    return m;
}

BranchMeasures branch_measures(const AssemblyCurve& c, const std::vector<sim::MicroRow>& micromodel, double sign, std::string solver) {
    return {std::move(solver), c.metrics.peak_stress, c.metrics.final_fraction,
            100.0 * max_difference_to_micromodel(c.result.rows, micromodel, sign), c.metrics.drop_fraction, c.result.rows.back().broken_tension};
}

}  // namespace

RunSummary summarize(const Scenario& scenario, const AssemblyRun& run) {
    const double sign = loading_sign(scenario);
    const AssemblyCurve& first = run.configurations.front();
    RunSummary s;
    for (const AssemblyCurve& c : run.configurations) s.configurations.push_back(configuration_measures(c));
    s.measures = s.configurations.front();
    if (run.configurations.size() > 1) {
        // The means stand for the packing; the other measures stay configuration 0's.
        const auto mean = [&](const std::string& key) -> std::optional<double> {
            std::vector<double> values;
            for (const Measures& m : s.configurations)
                if (const std::optional<double> v = m.value(key)) values.push_back(*v);
            s.statistics[key] = statistics(values);
            return values.empty() ? std::nullopt : std::optional<double>(s.statistics[key].mean);
        };
        s.measures.curve.young_modulus = mean("young_modulus_pa");
        s.measures.curve.peak_stress = *mean("peak_stress_pa");
        s.measures.curve.strain_at_peak = *mean("strain_at_peak");
        s.measures.poisson_ratio = mean("poisson_ratio");
        s.measures.coordination_number = mean("coordination_number");
    }
    const sim::FirstCrack& crack = first.result.first_crack;
    if (crack.step >= 0) s.first_crack = FirstCrack{crack.step, sign * crack.strain, crack.x, crack.y, first.first_crack_row, crack.tension};
    s.disks = first.disks;
    s.contacts = first.contacts;
    for (const AssemblyCurve& c : run.configurations) s.steps += c.result.steps;
    s.wall_time_s = run.wall_time_s;
    s.time_step_s = first.result.time_step;
    if (!run.comparison.empty()) {
        // Configuration 0 by both solvers: the ratios are this preset's solver over the other.
        const AssemblyCurve& other = run.comparison.front();
        SolverComparison c;
        c.solver = other_solver(scenario);
        c.other = configuration_measures(other);
        c.wall_time_s = run.comparison_wall_time_s;
        c.wall_time_ratio = run.wall_time_s / double(run.configurations.size()) / run.comparison_wall_time_s;
        c.peak_stress_ratio = first.metrics.peak_stress / other.metrics.peak_stress;
        if (first.metrics.young_modulus && other.metrics.young_modulus) c.young_modulus_ratio = *first.metrics.young_modulus / *other.metrics.young_modulus;
        c.max_pre_peak_difference_pct = 100.0 * compare_curves(other, first, sign).max_pre_peak_difference;
        s.comparison = c;
    }
    if (!run.micromodel.empty()) {
        const LoadingCurve curve = in_loading_sense(run.micromodel, sign);
        const sim::CurveMetrics micro = sim::measure_curve(curve.strain, curve.stress, {});
        PostPeakBranches b;
        b.micromodel_peak_stress = micro.peak_stress;
        b.micromodel_drop_fraction = micro.drop_fraction;
        b.branches[kind_name(scenario.test.post_peak)] = branch_measures(first, run.micromodel, sign, kind_name(scenario.solver.kind));
        b.branches[other_post_peak_branch_name(scenario)] = branch_measures(run.other_branch.front(), run.micromodel, sign, "implicit");
        s.post_peak_branches = b;
    }
    if (scenario.test.kind == TestKind::biaxial) s.biaxial = biaxial_measures(first, scenario.test.uniaxial.confining);
    s.cracks = crack_statistics(first);
    if (scenario.test.kind == TestKind::brazilian) {
        // Configuration 0's cracks, the configurations' mean strength.
        s.brazilian = brazilian_measures(first, scenario);
        s.brazilian->strength = s.measures.curve.peak_stress;
        s.brazilian->peaked = peaked_before_max_strain(s.measures.curve, scenario);
    }
    s.interrupted = run.interrupted;
    if (run.interrupted) s.resume_with = "rockdem resume " + run.folder;
    check_targets_and_provenance(s, scenario, scenario.solver.threads());
    std::int64_t capped = 0;
    for (const AssemblyCurve& c : run.configurations) capped += c.result.capped_relaxations;
    if (capped > 0)
        s.warnings.push_back(std::to_string(capped) + " dynamic-relaxation jumps of the implicit solver stopped at their step limit, "
                             "not balanced: the curve goes on from unsettled states there (rows of control \"relaxation\")");
    if (first.genesis && first.genesis->release.steps >= scenario.specimen.release_max_steps)
        s.warnings.push_back("the release from the genesis vessel stopped at its limit of " + std::to_string(scenario.specimen.release_max_steps) +
                             " steps with an unbalanced-force ratio of " + format_number(first.genesis->release.unbalanced_ratio, "%.3g") +
                             " (settled: under 0.01): the packing was tested unsettled");
    return s;
}

}  // namespace rockdem::workbench
