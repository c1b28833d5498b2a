#include "calibration.h"

#include "micro_run.h"
#include "preset_reader.h"
#include "report_common.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

namespace rockdem::workbench {

namespace {

Scenario with_values(const Scenario& base, const std::vector<FreeParameter>& free, const std::vector<double>& values,
                     double max_strain) {
    const std::string origin = "the calibration";
    std::vector<Assignment> changes = {{"test.max_strain", max_strain, origin}, {"test.stop_fraction", 0, origin}};
    for (std::size_t k = 0; k < free.size(); ++k) changes.push_back({free[k].path, values[k], origin});
    return assigned(base, changes);
}

}  // namespace

double rms_pct_of_peak(const std::vector<double>& model, const std::vector<CurvePoint>& target) {
    double peak = 0.0, sum = 0.0;
    for (std::size_t k = 0; k < target.size(); ++k) {
        peak = std::max(peak, std::abs(target[k].stress));
        sum += (model[k] - target[k].stress) * (model[k] - target[k].stress);
    }
    return target.empty() ? 0.0 : 100.0 * std::sqrt(sum / double(target.size())) / peak;
}

std::vector<MetricTarget> read_metric_targets(const std::string& file) {
    std::ifstream in(file);
    if (!in) throw PresetError(file, "", "cannot open the metrics file");
    const nlohmann::json d = nlohmann::json::parse(in, nullptr, false);
    if (d.is_discarded() || !d.is_object()) throw PresetError(file, "", "expected a JSON object of result.json keys and values");
    const std::vector<std::string>& keys = target_keys();
    const nlohmann::json weights = d.value("weights", nlohmann::json::object());
    std::vector<MetricTarget> out;
    for (const auto& [key, value] : d.items()) {
        if (key == "weights" || key == "source") continue;
        if (std::find(keys.begin(), keys.end(), key) == keys.end())
            throw PresetError(file, key, "expected one of " + [&] {
                std::string list;
                for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
                return list;
            }());
        if (!value.is_number() || value.get<double>() == 0.0 || !std::isfinite(value.get<double>()))
            throw PresetError(file, key, "expected a finite non-zero number, found " + value.dump());
        const nlohmann::json w = weights.value(key, nlohmann::json(1.0));
        if (!w.is_number() || w.get<double>() <= 0.0) throw PresetError(file, "weights." + key, "expected a positive number, found " + w.dump());
        out.push_back({key, value.get<double>(), w.get<double>()});
    }
    if (out.empty()) throw PresetError(file, "", "expected at least one metric");
    return out;
}


double micro_misfit(const Scenario& scenario, const std::vector<CurvePoint>& target, std::vector<double>* fitted,
                    const std::vector<MetricTarget>& metrics, std::vector<double>* metric_values, double* curve_rms) {
    const MicroRun run = run_micro(scenario);
    const std::vector<sim::MicroRow>& rows = run.curves.front().rows;
    if (rows.size() < 2) return std::numeric_limits<double>::infinity();
    const std::vector<double> model = stress_at_strains(rows, target, loading_sign(scenario));
    const double rms = rms_pct_of_peak(model, target);
    if (fitted) *fitted = model;
    if (curve_rms) *curve_rms = rms;
    double objective = rms * rms;
    if (metric_values) metric_values->clear();
    for (const MetricTarget& m : metrics) {
        // A curve without the measure (no drop, say) misses it by 1000 %: worse than any curve
        // that has it, so the search does not settle where the measure vanishes.
        const std::optional<double> v = curve_metric(run.curves.front().metrics, m.key);
        if (metric_values) metric_values->push_back(v.value_or(std::numeric_limits<double>::quiet_NaN()));
        const double error = v ? 100.0 * (*v - m.value) / m.value : 1000.0;
        objective += m.weight * error * error;
    }
    return std::sqrt(objective);
}

MicroFit fit_micromodel(const Scenario& base, const std::vector<CurvePoint>& target, const std::vector<FreeParameter>& free,
                        const std::vector<MetricTarget>& metrics, int max_evaluations) {
    const auto start = std::chrono::steady_clock::now();
    const std::size_t n = free.size();
    // Without a curve the model runs its preset's strain range.
    double max_strain = target.empty() ? base.test.protocol.max_strain / 1.001 : 0.0;
    for (const CurvePoint& p : target) max_strain = std::max(max_strain, std::abs(p.strain));
    MicroFit fit;
    const auto to_values = [&](const std::vector<double>& u) {
        std::vector<double> v(n);
        for (std::size_t k = 0; k < n; ++k) v[k] = free[k].lower + std::clamp(u[k], 0.0, 1.0) * (free[k].upper - free[k].lower);
        return v;
    };
    const auto misfit = [&](const std::vector<double>& u) {
        ++fit.evaluations;
        try {
            return micro_misfit(with_values(base, free, to_values(u), 1.001 * max_strain), target, nullptr, metrics);
        } catch (const PresetError&) {
            return std::numeric_limits<double>::infinity();  // outside what the preset rules allow
        }
    };
    std::vector<double> best(n);
    for (std::size_t k = 0; k < n; ++k) best[k] = (free[k].start - free[k].lower) / (free[k].upper - free[k].lower);
    double best_value = misfit(best);
    // Nelder–Mead (reflection 1, expansion 2, contraction ½, shrink ½), restarted from the best
    // point with a simplex half the size each time, down to 1e-4 of the ranges.
    for (double size = 0.2; size > 1e-4 && fit.evaluations < max_evaluations; size *= 0.5) {
        std::vector<std::vector<double>> simplex(n + 1, best);
        std::vector<double> value(n + 1, best_value);
        for (std::size_t k = 0; k < n; ++k) {
            simplex[k + 1][k] += best[k] + size <= 1.0 ? size : -size;
            value[k + 1] = misfit(simplex[k + 1]);
        }
        for (int iteration = 0; iteration < 400 && fit.evaluations < max_evaluations; ++iteration) {
            std::vector<std::size_t> order(n + 1);
            std::iota(order.begin(), order.end(), 0);
            std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return value[a] < value[b]; });
            const std::size_t lo = order.front(), hi = order.back(), second = order[n - 1];
            if (value[hi] - value[lo] < 1e-9 * (1.0 + value[lo])) break;
            std::vector<double> centre(n, 0.0);
            for (std::size_t v : order)
                if (v != hi)
                    for (std::size_t k = 0; k < n; ++k) centre[k] += simplex[v][k] / double(n);
            const auto along = [&](double t) {
                std::vector<double> p(n);
                for (std::size_t k = 0; k < n; ++k) p[k] = centre[k] + t * (simplex[hi][k] - centre[k]);
                return p;
            };
            const std::vector<double> reflected = along(-1.0);
            const double fr = misfit(reflected);
            if (fr < value[lo]) {
                const std::vector<double> expanded = along(-2.0);
                const double fe = misfit(expanded);
                if (fe < fr) { simplex[hi] = expanded; value[hi] = fe; }
                else { simplex[hi] = reflected; value[hi] = fr; }
            } else if (fr < value[second]) {
                simplex[hi] = reflected;
                value[hi] = fr;
            } else {
                const std::vector<double> contracted = along(fr < value[hi] ? -0.5 : 0.5);
                const double fc = misfit(contracted);
                if (fc < std::min(fr, value[hi])) {
                    simplex[hi] = contracted;
                    value[hi] = fc;
                } else {
                    for (std::size_t v = 0; v <= n; ++v) {
                        if (v == lo) continue;
                        for (std::size_t k = 0; k < n; ++k) simplex[v][k] = simplex[lo][k] + 0.5 * (simplex[v][k] - simplex[lo][k]);
                        value[v] = misfit(simplex[v]);
                    }
                }
            }
        }
        const std::size_t lo = std::size_t(std::min_element(value.begin(), value.end()) - value.begin());
        if (value[lo] < best_value) {
            best = simplex[lo];
            best_value = value[lo];
        }
    }
    fit.values = to_values(best);
    fit.objective = micro_misfit(with_values(base, free, fit.values, 1.001 * max_strain), target, &fit.fitted_stress, metrics,
                                 &fit.metric_values, &fit.rms_pct_of_peak);
    fit.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return fit;
}

}  // namespace rockdem::workbench
