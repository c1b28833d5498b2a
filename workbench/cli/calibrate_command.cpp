// `rockdem calibrate`: the micromodel fitted to laboratory targets (step 1), upscaled to a
// packing (step 2) and checked on it (step 3), with the evidence (issue 7); a packing preset
// (the parallel bond's, which has no micromodel, or the paper's law's) fitted on its packing
// itself (issue 41).
#include "workbench/studies/calibration.h"
#include "workbench/output/report.h"
#include "workbench/cli/commands.h"
#include "workbench/output/figures.h"
#include "workbench/run/micro_run.h"
#include "workbench/system/output_files.h"
#include "workbench/preset/preset_reader.h"
#include "workbench/preset/parameters.h"
#include "render/plot.h"
#include "workbench/system/formatting.h"
#include "workbench/studies/sweep.h"
#include "workbench/studies/upscaling.h"
#include "workbench/preset/scenario_reader.h"
#include "workbench/output/run_folder.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace rockdem::workbench {

namespace fs = std::filesystem;

namespace {

// --packing KIND: a packing's kind.
SpecimenKind packing_named(const std::string& word) {
    const std::vector<std::string>& kinds = kind_names<SpecimenKind>();
    if (word == kind_name(SpecimenKind::micromodel) || std::find(kinds.begin(), kinds.end(), word) == kinds.end())
        throw PresetError("--packing " + word, "", "expected square, hexagonal, irregular or random");
    return kind_named<SpecimenKind>(word);
}

// The calibrated model run over the target's strains (or its preset's).
Scenario over_target(const Scenario& s, const std::vector<CurvePoint>& target, std::vector<Assignment> changes = {}) {
    if (!target.empty()) changes.push_back({"test.max_strain", 1.001 * target.back().strain, "the calibration's target curve"});
    if (!fits_packing(s)) changes.push_back({"test.stop_fraction", 0, "the calibration"});  // a packing stops as its preset says (with_values)
    return assigned(s, changes);
}

// Sensitivity: per free parameter, the objective when its value moves 1 % from the optimum (the larger of ±).
std::vector<double> sensitivities(const Scenario& calibrated, const std::vector<FreeParameter>& free, const ModelFit& fit,
                                  const std::vector<CurvePoint>& target, const std::vector<MetricTarget>& metrics) {
    std::vector<double> objective_at_1pct;
    for (std::size_t k = 0; k < free.size(); ++k) {
        double worst = 0.0;
        for (double f : {0.99, 1.01})
            worst = std::max(worst, model_misfit(over_target(calibrated, target, {{free[k].path, f * fit.values[k], "the sensitivity"}}),
                                                 target, nullptr, metrics));
        objective_at_1pct.push_back(worst);
    }
    return objective_at_1pct;
}

// What a calibration found, typed: written to result.json and report.html at the end.
struct CalibrationResult {
    ModelFit fit;
    std::vector<FreeParameter> free;
    std::vector<MetricTarget> metrics;
    std::vector<double> objective_at_1pct;  // per free parameter
    std::optional<PackingCalibration> packing;
    // The packing's mean curve against the target curve, % of its peak: whole, and up to the peak.
    std::optional<double> packing_rms_pct, packing_pre_peak_rms_pct;
    std::vector<double> packing_stress;  // at the target's strains, loading sense
    Optimizer optimizer = Optimizer::nelder_mead;
    std::vector<std::string> warnings;   // parameters that ended on a bound, a budget spent
    std::vector<std::string> widened;    // bounds the data chose, widened where a fit ended on them
    // A joint calibration upscaled: the final packing in the other sense, its mean peak against
    // the other sense's peak_stress_pa target.
    struct OtherSense {
        std::string test;
        double peak = 0.0, target = 0.0;
        std::vector<double> peaks;  // each configuration's
    };
    std::optional<OtherSense> packing_other_sense;
};

// The model's value of metric target k, none where the curve has none.
std::optional<double> metric_value(const CalibrationResult& r, std::size_t k) {
    return std::isnan(r.fit.metric_values[k]) ? std::nullopt : std::optional<double>(r.fit.metric_values[k]);
}
double metric_error_pct(const CalibrationResult& r, std::size_t k) {
    return 100.0 * (r.fit.metric_values[k] - r.metrics[k].value) / r.metrics[k].value;
}

nlohmann::json calibration_json(const CalibrateOptions& options, const CalibrationResult& r) {
    nlohmann::json metric_rows = nlohmann::json::array();
    for (std::size_t k = 0; k < r.metrics.size(); ++k)
        metric_rows.push_back({{"key", r.metrics[k].label()}, {"target", r.metrics[k].value}, {"weight", r.metrics[k].weight},
                               {"model", optional_number(metric_value(r, k))}, {"error_pct", metric_error_pct(r, k)}});
    nlohmann::json result = {{"fit_rms_pct_of_peak", r.fit.rms_pct_of_peak}, {"objective", r.fit.objective}, {"metrics", metric_rows},
                             {"evaluations", r.fit.evaluations}, {"wall_time_s", r.fit.wall_time_s},
                             {"fitted", nlohmann::json::object()}, {"start", nlohmann::json::object()}, {"bounds", nlohmann::json::object()},
                             {"sensitivity", nlohmann::json::object()},
                             {"target_curve", options.target_curve}, {"base_preset", options.preset},
                             {"optimizer", optimizer_name(r.optimizer)}, {"warnings", r.warnings},
                             {"widened", r.widened}};
    for (std::size_t k = 0; k < r.free.size(); ++k) {
        const std::string& path = r.free[k].path;
        result["fitted"][path] = r.fit.values[k];
        result["start"][path] = r.free[k].start;
        result["bounds"][path] = {r.free[k].lower, r.free[k].upper};
        result["sensitivity"][path] = {{"objective_at_1pct", r.objective_at_1pct[k]}};
    }
    if (r.packing) {
        result["packing"] = packing_json(*r.packing);
        if (r.packing_rms_pct) result["packing"]["rms_pct_of_peak"] = *r.packing_rms_pct;
        if (r.packing_pre_peak_rms_pct) result["packing"]["pre_peak_rms_pct_of_peak"] = *r.packing_pre_peak_rms_pct;
        if (const auto& o = r.packing_other_sense)
            result["packing"]["other_sense"] = {{"test", o->test}, {"peak_stress_pa", o->peak}, {"configurations_peak_stress_pa", o->peaks},
                                                {"target_peak_stress_pa", o->target}, {"error_pct", 100.0 * (o->peak / o->target - 1.0)}};
    }
    return result;
}

// What the fit runs: "micromodel", or a packing preset's packing ("random packing").
std::string model_name(const Scenario& base) { return fits_packing(base) ? kind_name(base.specimen.kind) + " packing" : "micromodel"; }

// Five significant digits: the report is read, result.json keeps every digit.
std::string brief(double v) { return format_number(v, "%.5g"); }

std::string stress_label(double sign) { return sign > 0.0 ? "tensile stress (MPa)" : "compressive stress (MPa)"; }

// Rows (tension positive) as a series in the loading sense, ‰ and MPa.
template <class Row>
render::Series loading_series(const std::string& label, const std::vector<Row>& rows, double sign, std::size_t colour, float thickness) {
    std::vector<double> x, y;
    for (const Row& r : rows) {
        x.push_back(sign * r.strain * 1e3);
        y.push_back(sign * r.stress / 1e6);
    }
    return series_of(label, x, y, colour, thickness);
}

// scatter.png: every configuration's curve on the packing, the micromodel's, the target's
// (in the loading sense already).
void write_scatter_plot(const fs::path& file, const std::string& title, const PackingStage& stage, const ModelCurve& model,
                        const std::vector<CurvePoint>& target, double sign, int width, int height) {
    render::PlotSpec plot{title, "axial strain (‰)", stress_label(sign), false, false, {}, {}, {}};
    if (!target.empty()) plot.series.push_back(loading_series("target curve", target, 1.0, 2, 6.0f));
    plot.series.push_back(loading_series("micromodel fit", model.rows, sign, 0, 2.0f));
    for (std::size_t k = 0; k < stage.run.configurations.size(); ++k)
        plot.series.push_back(loading_series(k == 0 ? "packing, each configuration" : "", stage.run.configurations[k].result.rows, sign, 1, 1.5f));
    write_plots(file, {plot}, width, height);
}

std::string cell(double v) { return "<td>" + brief(v) + "</td>"; }

std::string stage_table(const std::string& title, const PackingStage& stage, const PackingCalibration& c) {
    std::string html = "<h3>" + title + "</h3>\n<table><tr><th>configuration</th><th>E (Pa)</th><th>peak (Pa)</th></tr>\n";
    for (std::size_t k = 0; k < stage.run.configurations.size(); ++k)
        html += "<tr><td>" + std::to_string(k) + "</td>" + cell(*stage.run.configurations[k].metrics.young_modulus) +
                cell(stage.run.configurations[k].metrics.peak_stress) + "</tr>\n";
    const auto row = [&](const std::string& name, double e, double p) { return "<tr><td>" + name + "</td>" + cell(e) + cell(p) + "</tr>\n"; };
    html += row("mean", stage.modulus.mean, stage.peak.mean) + row("standard deviation", stage.modulus.deviation, stage.peak.deviation) +
            row("min", stage.modulus.min, stage.peak.min) + row("max", stage.modulus.max, stage.peak.max) +
            row("micromodel (target)", c.micro_modulus, c.micro_peak) +
            row("mean error %", 100.0 * (stage.modulus.mean / c.micro_modulus - 1.0), 100.0 * (stage.peak.mean / c.micro_peak - 1.0));
    std::string law;
    for (const ShownBlock& block : shown_law(stage.preset))
        for (const std::string& v : block.values) law += (law.empty() ? "" : ", ") + v;
    return html + "</table>\n<p>Contact law: " + html_escape(law) + "; " + std::to_string(stage.run.configurations.front().disks) + " disks, " +
           brief(stage.run.wall_time_s) + " s.</p>\n";
}

std::string law_row(const std::string& name, const ExponentialLaw& law) {
    const auto pm = [](double v, double e) { return "<td>" + brief(v) + (std::isfinite(e) ? " ± " + brief(e) : "") + "</td>"; };
    if (!law.size_effect) return "<tr><td>" + name + "</td><td>0 (no size effect)</td>" + pm(law.b, law.b_error) + "<td>—</td>" + cell(law.rms) + "</tr>\n";
    return "<tr><td>" + name + "</td>" + pm(law.a, law.a_error) + pm(law.b, law.b_error) + pm(law.c, law.c_error) + cell(law.rms) + "</tr>\n";
}

std::string packing_html(const PackingCalibration& c) {
    std::string html = "<h2>Upscaling to the " + kind_name(c.kind) + " packing</h2>\n";
    if (c.study) {
        const ScalingStudy& s = *c.study;
        html += "<p>Scaling study (paper §5): " + std::to_string(s.runs.size()) + " runs in " + brief(s.wall_time_s) +
                " s, fitted with y = A e<sup>−Cx</sup> + B, x = L/R (L the width, R the radius; the paper counts Configuration O as "
                "L/R = 25, i.e. in diameters, which halves C). Errors are standard errors from the residuals.</p>\n"
                "<img src=\"scaling.png\" alt=\"scaling laws\">\n<table><tr><th>law</th><th>A</th><th>B</th><th>C</th><th>rms</th></tr>\n" +
                law_row("Phi_E = E/E_micro, E_t/E_n " + brief(s.ratios.front()), s.modulus) +
                law_row("Phi_t = peak/peak_micro", s.strength);
        for (std::size_t k = 1; k < s.ratios.size(); ++k) html += law_row("Phi_E, E_t/E_n " + brief(s.ratios[k]), s.modulus_by_ratio[k]);
        html += "<tr><td>paper, modulus</td><td>−2.0</td><td>0.98</td><td>0.26</td><td></td></tr>\n</table>\n<p>At the target L/R = " +
                brief(s.target_size) + ": Phi_E " + brief(c.modulus_factor) + ", Phi_t " + brief(c.strength_factor) +
                "; the conversion divides the contact moduli by Phi_E and the strengths by Phi_t.</p>\n";
    } else {
        html += "<p>Exact conversion (model.md §7): Phi_E = 1, Phi_t = ½.</p>\n";
    }
    html += "<img src=\"scatter.png\" alt=\"packing curves\">\n" + stage_table("Converted", c.converted, c);
    if (c.corrected) html += stage_table("Corrected on its own runs (" + std::to_string(c.corrections) + " correction" +
                                         (c.corrections > 1 ? "s" : "") + ")", *c.corrected, c);
    if (!c.converged)
        html += "<p><strong>The corrections did not converge:</strong> the final mean E and peak are " +
                brief(100.0 * (c.final_stage().modulus.mean / c.micro_modulus - 1.0)) + " % and " +
                brief(100.0 * (c.final_stage().peak.mean / c.micro_peak - 1.0)) +
                " % off the micromodel's. This packing's failure does not scale with its contact law (buckling, sliding, a "
                "changed failure pattern), so the homogeneous conversion cannot reproduce it.</p>\n";
    return html + "<p>Final contact stiffness against the square packing's (the micromodel's E_n): " +
           brief(100.0 * c.stiffness_change_vs_square) + " % (the paper needed ≈ −20 % for its irregular packings). Packing stage " +
           brief(c.wall_time_s) + " s.</p>\n";
}

// One paragraph per line, e.g. the warnings (`css` "bad") or the bounds widened.
std::string lines_html(const std::vector<std::string>& lines, const char* label, const char* css) {
    std::string html;
    for (const std::string& w : lines) html += "<p class=\"" + std::string(css) + "\"><b>" + label + "</b>: " + html_escape(w) + "</p>\n";
    return html;
}
std::string other_sense_html(const CalibrationResult& r) {
    const auto& o = r.packing_other_sense;
    if (!o) return "";
    return "<h2>The packing in " + o->test + "</h2>\n<p>The same calibrated packing in " + o->test + ": peak " + brief(o->peak / 1e6) +
           " MPa (the mean of " + std::to_string(o->peaks.size()) + " configuration" + (o->peaks.size() > 1 ? "s" : "") + ") against the target's " +
           brief(o->target / 1e6) + " MPa: " + brief(100.0 * (o->peak / o->target - 1.0)) + " %.</p>\n";
}
// report.html: the fit, the micromodel's parameters and measures, the packing's upscaling.
std::string report_html(const Scenario& base, const CalibrateOptions& options, std::size_t curve_points, const CalibrationResult& r) {
    const ModelFit& fit = r.fit;
    std::string rows;
    for (std::size_t k = 0; k < r.free.size(); ++k)
        rows += "<tr><td>" + r.free[k].path + "</td>" + cell(r.free[k].start) + cell(fit.values[k]) + cell(r.objective_at_1pct[k]) + "</tr>\n";
    for (std::size_t k = 0; k < r.metrics.size(); ++k) {
        const std::optional<double> model = metric_value(r, k);
        rows += "<tr><td>target " + r.metrics[k].label() + "</td>" + cell(r.metrics[k].value) + "<td>" + (model ? brief(*model) : std::string("none")) +
                "</td><td>" + (model ? brief(metric_error_pct(r, k)) + " %" : std::string()) + "</td></tr>\n";
    }
    return html_page_start(base.name + " calibration", base.material.rock + ": calibration of " + base.name) + "<p>Target: " +
           html_escape(curve_points == 0 ? std::string("metrics only") : options.target_curve) + " (" + std::to_string(curve_points) + " curve points, " +
           std::to_string(r.metrics.size()) + " metrics). Objective " + brief(fit.objective) + ", curve RMS " +
           brief(fit.rms_pct_of_peak) + " % of peak after " + std::to_string(fit.evaluations) + " runs of the " + model_name(base) + ", " +
           brief(fit.wall_time_s) + " s." +
           (r.packing_rms_pct ? " The " + options.packing + " packing with the converted parameters: RMS " + brief(*r.packing_rms_pct) +
                                    " % of peak over the whole curve, " + brief(*r.packing_pre_peak_rms_pct) + " % up to the target's peak."
                              : "") +
           "</p>\n" + lines_html(r.widened, "Widened", "") + lines_html(r.warnings, "Warning", "bad") + "<img src=\"fit.png\" alt=\"fit\">\n<h2>The " + model_name(base) + "</h2>\n<table><tr><th>parameter</th><th>start</th><th>fitted</th>"
           "<th>objective with it 1 % off (metric rows: error)</th></tr>\n" + rows + "</table>\n" +
           (r.packing ? packing_html(*r.packing) : std::string()) + other_sense_html(r) +
           "<p>Data: <a href=\"fit.csv\">fit.csv</a>, <a href=\"calibrated.json\">calibrated.json</a> "
           "(a preset for rockdem run), <a href=\"result.json\">result.json</a></p>" + html_page_end;
}

// fit.csv: the target's points with the fit (and the packing's mean) there, or the calibrated
// model's own curve when the target is metrics only.
std::string fit_csv(const std::vector<CurvePoint>& target, const CalibrationResult& r, const ModelCurve& model, double sign) {
    const ModelFit& fit = r.fit;
    const std::vector<double>& packing_stress = r.packing_stress;
    std::string csv = std::string("strain,target_stress_pa,fitted_stress_pa") + (packing_stress.empty() ? "" : ",packing_stress_pa") + "\n";
    for (std::size_t k = 0; k < target.size(); ++k) {
        csv += format_number(sign * target[k].strain) + "," + format_number(sign * target[k].stress) + "," + format_number(sign * fit.fitted_stress[k]);
        if (!packing_stress.empty()) csv.append(",").append(format_number(sign * packing_stress[k]));
        csv += "\n";
    }
    if (target.empty())  // metrics only: the calibrated model's own curve
        for (const CurvePoint& row : model.rows) csv += format_number(row.strain) + ",," + format_number(row.stress) + "\n";
    return csv;
}

// fit.png: the target, the fit and the packing's mean; beside them, with a target curve, the residuals.
void write_fit_plot(const fs::path& file, const Scenario& base, const CalibrateOptions& options, const std::vector<CurvePoint>& target,
                    const CalibrationResult& r, const ModelCurve& model, double sign) {
    const ModelFit& fit = r.fit;
    const std::vector<double>& packing_stress = r.packing_stress;
    render::PlotSpec plot{base.name + ": calibration", "axial strain (‰)", stress_label(sign), false, false, {}, {}, {}};
    const auto at_target = [&](const std::string& label, const std::vector<double>& stress, std::size_t colour, float thickness) {
        if (stress.empty()) return;
        std::vector<double> x, y;
        for (std::size_t k = 0; k < target.size(); ++k) {
            x.push_back(target[k].strain * 1e3);
            y.push_back(stress[k] / 1e6);
        }
        plot.series.push_back(series_of(label, x, y, colour, thickness));
    };
    std::vector<double> target_stress;
    for (const CurvePoint& p : target) target_stress.push_back(p.stress);
    at_target("target curve", target_stress, 2, 6.0f);  // wide, so that an exact fit does not hide it
    if (target.empty()) {
        plot.series.push_back(loading_series(model_name(base) + " fit", model.rows, sign, 0, 2.0f));
        for (const MetricTarget& m : r.metrics)
            if (m.key == "peak_stress_pa") plot.levels.push_back({m.value / 1e6, "target peak", render::series_color(2)});
    }
    at_target(model_name(base) + " fit", fit.fitted_stress, 0, 2.0f);
    at_target(options.packing + " packing (mean of configurations)", packing_stress, 1, 2.0f);
    const int width = base.output.frame_width, height = base.output.frame_height;
    if (target.empty()) {
        write_plots(file, {plot}, width, height);
    } else {
        // Beside the fit, its residuals in % of the target's peak.
        double peak = 0.0;
        for (const CurvePoint& p : target) peak = std::max(peak, std::abs(p.stress));
        render::PlotSpec residuals{"residuals", "axial strain (‰)", "model − target (% of the target's peak)", false, false, {}, {}, {}};
        const auto residual = [&](const std::string& label, const std::vector<double>& stress, std::size_t colour) {
            if (stress.empty()) return;
            std::vector<double> x, y;
            for (std::size_t k = 0; k < target.size(); ++k) {
                x.push_back(target[k].strain * 1e3);
                y.push_back(100.0 * (stress[k] - target[k].stress) / peak);
            }
            residuals.series.push_back(series_of(label, x, y, colour));
        };
        residual(model_name(base) + " fit", fit.fitted_stress, 0);
        residual(options.packing + " packing", packing_stress, 1);
        write_plots(file, {plot, residuals}, 2 * width, height);
    }
}

}  // namespace

int calibrate_command(const CalibrateOptions& options) {
    const Scenario base = load_scenario(options.preset, parse_assignments(options.overrides, "--set"));
    const bool monotonic = base.test.kind == TestKind::traction || base.test.kind == TestKind::compression;
    if (!monotonic)
        throw PresetError(options.preset, "test.kind", "calibrate fits a test in traction or compression: expected test.kind traction or compression, found " +
                                                       kind_name(base.test.kind));
    if (base.material.law == sim::LawKind::parallel_bond && !fits_packing(base))
        throw PresetError(options.preset, "specimen.kind", "the parallel bond has no micromodel (its bonds join disks of a packing): expected a packing "
                                                           "preset, found " + kind_name(base.specimen.kind));
    if (fits_packing(base) && !options.packing.empty())
        throw PresetError("--packing " + options.packing, "", "expected no --packing with a packing preset: the fit runs its packing itself");
    const double sign = loading_sign(base);
    if (options.target_curve.empty() && options.target_metrics.empty())
        throw PresetError("rockdem calibrate", "", "expected --target-curve CURVE.csv, --target-metrics M.json or both");
    if (options.packing.empty() && !options.packing_overrides.empty())
        throw PresetError("--packing-set", "", "expected --packing too");
    const bool to_packing = !options.packing.empty();
    const SpecimenKind packing_kind = to_packing ? packing_named(options.packing) : SpecimenKind::square;
    const std::vector<Assignment> packing_changes = parse_assignments(options.packing_overrides, "--packing-set");
    // A bad --packing-set is refused before the fit.
    if (to_packing) packing_template(base, packing_kind, packing_changes);
    // The target in the loading sense, as the model's measures are.
    const std::vector<CurvePoint> target =
        options.target_curve.empty() ? std::vector<CurvePoint>{} : signed_curve(read_curve_csv(options.target_curve), sign);
    for (const CurvePoint& p : target)
        if (p.strain < 0.0)
            throw PresetError(options.target_curve, "strain", std::string("expected ") + (sign > 0.0 ? "positive strains (tension positive: a traction curve)" :
                                                                                     "negative strains (tension positive: a compression curve)") +
                                                                  " for the base preset's " + kind_name(base.test.kind) + " test, found " + format_number(sign * p.strain));
    CalibrationResult r;
    r.metrics = options.target_metrics.empty() ? std::vector<MetricTarget>{} : read_metric_targets(options.target_metrics);
    for (MetricTarget& m : r.metrics) {
        if (m.test == kind_name(base.test.kind)) m.test.clear();  // a section of the base's own test
        if (m.key == "poisson_ratio" && !fits_packing(base))
            throw PresetError(options.target_metrics, m.label(), "expected a packing preset: the micromodel has no lateral strain");
    }
    // The fit starts from the preset moved onto the data's modulus and peak.
    const Scenario start = scaled_to_data(base, start_from_data(target, r.metrics));
    r.free = free_parameters(start, options.free, r.metrics);
    const fs::path folder = output_folder(options.out, base.name + "-calibration", options.force);

    // Step 1: the micromodel (or the packing of a packing preset).
    r.optimizer = optimizer_named(options.optimizer);
    const int max_runs = options.max_runs > 0 ? options.max_runs : fits_packing(base) ? 300 : 4000;
    WideningFit widening = fit_widening(start, target, r.free, r.metrics, max_runs, r.optimizer,
                                        [](const std::string& w) { std::cerr << "rockdem: note: " << w << "\n"; });
    r.fit = std::move(widening.fit);
    r.free = std::move(widening.free);
    r.widened = std::move(widening.widened);
    const ModelFit& fit = r.fit;
    r.warnings = fit_warnings(r.free, fit, max_runs);
    for (const std::string& warning : r.warnings) std::cerr << "rockdem: warning: " << warning << "\n";
    std::vector<Assignment> fitted;
    for (std::size_t k = 0; k < r.free.size(); ++k) fitted.push_back({r.free[k].path, fit.values[k], "the fit"});
    const Scenario calibrated = assigned(start, fitted);
    r.objective_at_1pct = sensitivities(calibrated, r.free, fit, target, r.metrics);
    const ModelCurve model = run_model(over_target(calibrated, target));

    // Steps 2 and 3: the packing.
    std::string calibrated_json = calibrated.document_text();
    std::optional<PackingCalibration>& packing = r.packing;
    std::vector<double>& packing_stress = r.packing_stress;
    if (to_packing) {
        const sim::CurveMetrics& m = model.metrics;
        if (!m.young_modulus) throw std::runtime_error("the calibrated micromodel has no modulus: nothing to upscale");
        packing = calibrate_packing(calibrated, packing_kind, packing_changes, *m.young_modulus, m.peak_stress);
        calibrated_json = packing->final_stage().preset.document_text();
        if (!packing->converged)
            std::cerr << "rockdem: warning: the " << options.packing << " packing's mean E and peak stay "
                      << brief(100.0 * (packing->final_stage().modulus.mean / packing->micro_modulus - 1.0)) << " % and "
                      << brief(100.0 * (packing->final_stage().peak.mean / packing->micro_peak - 1.0))
                      << " % off the micromodel's after 3 corrections (see report.html)\n";
        if (!target.empty()) {
            // The mean over the configurations, against the target.
            const std::vector<AssemblyCurve>& configurations = packing->final_stage().run.configurations;
            packing_stress.assign(target.size(), 0.0);
            for (const AssemblyCurve& c : configurations) {
                const std::vector<double> s = stress_at_strains(c.result.rows, target, sign);
                for (std::size_t k = 0; k < s.size(); ++k) packing_stress[k] += s[k] / double(configurations.size());
            }
            r.packing_rms_pct = rms_pct_of_peak(packing_stress, target);
            // Up to the target's peak: past it a packing localizes (one row softens while the
            // rest unload), which no single contact shows.
            const std::size_t peak = std::size_t(std::max_element(target.begin(), target.end(), [](const CurvePoint& a, const CurvePoint& b) {
                                                     return a.stress < b.stress;
                                                 }) - target.begin());
            const std::vector<CurvePoint> rising(target.begin(), target.begin() + std::ptrdiff_t(peak + 1));
            r.packing_pre_peak_rms_pct = rms_pct_of_peak(std::vector<double>(packing_stress.begin(), packing_stress.begin() + std::ptrdiff_t(peak + 1)), rising);
        }
    }

    if (packing) {
        // A joint calibration: the calibrated packing in the other sense too, against its peak.
        for (const MetricTarget& m : r.metrics) {
            if (m.test.empty() || m.key != "peak_stress_pa") continue;
            const Scenario& final_preset = packing->final_stage().preset;
            const double max_strain = 3.0 * m.value / final_preset.material.contact.normal_modulus;
            const Scenario other = assigned(final_preset, {{"test.kind", m.test, "the joint calibration"}, {"test.max_strain", max_strain, "the joint calibration"}});
            const AssemblyRun run = run_assembly(other);
            CalibrationResult::OtherSense o{m.test, 0.0, m.value, {}};
            for (const AssemblyCurve& c : run.configurations) o.peaks.push_back(c.metrics.peak_stress);
            o.peak = statistics(o.peaks).mean;
            if (!options.quiet)
                std::cout << "the " << options.packing << " packing in " << m.test << ": peak " << brief(o.peak / 1e6) << " MPa against "
                          << brief(m.value / 1e6) << " MPa (" << brief(100.0 * (o.peak / m.value - 1.0)) << " %)\n";
            r.packing_other_sense = o;
        }
    }
    write_fit_plot(folder / "fit.png", base, options, target, r, model, sign);
    const int width = base.output.frame_width, height = base.output.frame_height;
    if (packing) {
        write_scatter_plot(folder / "scatter.png", base.material.rock + " on the " + options.packing + " packing", packing->final_stage(),
                           model, target, sign, width, height);
        if (packing->study) write_scaling_plot(folder / "scaling.png", *packing->study, 2 * width, height);
    }

    // The calibration's packing runs write no folders; with --packing-set output.vtk=true the
    // calibrated packing runs once more into packing/ with every output of `rockdem run`.
    if (packing && packing->final_stage().preset.output.vtk) {
        fs::create_directories(folder / "packing");
        run_into(packing->final_stage().preset, folder / "packing", true);
    }
    write_file_atomically(folder / "calibrated.json", calibrated_json + "\n");
    write_file_atomically(folder / "fit.csv", fit_csv(target, r, model, sign));
    write_file_atomically(folder / "result.json", calibration_json(options, r).dump(2) + "\n");
    write_file_atomically(folder / "report.html", report_html(base, options, target.size(), r));
    std::cout << (options.quiet ? "" : "report: ") << (options.quiet ? folder : folder / "report.html").string() << "\n";
    return 0;
}

}  // namespace rockdem::workbench
