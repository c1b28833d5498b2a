#include "workbench/studies/calibration.h"

#include "workbench/run/assembly_run.h"
#include "workbench/run/micro_run.h"
#include "workbench/preset/preset_reader.h"
#include "workbench/preset/law_scaling.h"
#include "workbench/preset/parameters.h"
#include "workbench/system/formatting.h"
#include "workbench/preset/scenario_reader.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlopt.hpp>
#include <numeric>

namespace rockdem::workbench {

namespace {

// A packing keeps its preset's stop rule: once broken it carries next to nothing, which the
// curve's last row holds on over the target's strains left (stress_at_strains), and running on
// cost the implicit solver thousands of load steps on the fragments (16 s of a 0.3 s run).
Scenario with_values(const Scenario& base, const std::vector<FreeParameter>& free, const std::vector<double>& values,
                     double max_strain) {
    const std::string origin = "the calibration";
    std::vector<Assignment> changes = {{"test.max_strain", max_strain, origin}};
    if (!fits_packing(base)) changes.push_back({"test.stop_fraction", 0, origin});
    for (std::size_t k = 0; k < free.size(); ++k) changes.push_back({free[k].path, values[k], origin});
    return assigned(base, changes);
}

}  // namespace

bool fits_packing(const Scenario& s) { return s.specimen.is_assembly(); }

double preset_max_strain(const Scenario& s) { return s.specimen.is_assembly() ? s.test.uniaxial.max_strain : s.test.protocol.max_strain; }

ModelCurve run_model(const Scenario& s) {
    ModelCurve out;
    const auto rows_of = [&](const auto& rows) {
        for (const auto& r : rows) out.rows.push_back({r.strain, r.stress});
    };
    if (fits_packing(s)) {
        const AssemblyCurve c = run_assembly(s).configurations.front();
        rows_of(c.result.rows);
        out.metrics = c.metrics;
        out.poisson_ratio = c.poisson_ratio;
    } else {
        const MicroCurve c = run_micro(s).curves.front();
        rows_of(c.rows);
        out.metrics = c.metrics;
    }
    return out;
}

std::optional<double> model_metric(const ModelCurve& model, const std::string& key) {
    return key == "poisson_ratio" ? model.poisson_ratio : curve_metric(model.metrics, key);
}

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
    // The curve's measures, and a packing's Poisson's ratio.
    std::vector<std::string> keys = target_keys();
    keys.push_back("poisson_ratio");
    std::vector<MetricTarget> out;
    const auto read_section = [&](const nlohmann::json& section, const std::string& test) {
        const std::string prefix = test.empty() ? "" : test + ".";
        const nlohmann::json weights = section.value("weights", nlohmann::json::object());
        for (const auto& [key, value] : section.items()) {
            if (key == "weights" || key == "source" || (test.empty() && (key == "traction" || key == "compression"))) continue;
            if (std::find(keys.begin(), keys.end(), key) == keys.end())
                throw PresetError(file, prefix + key, "expected one of " + [&] {
                    std::string list;
                    for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
                    return list;
                }() + (test.empty() ? ", or a \"traction\" or \"compression\" section" : ""));
            if (!value.is_number() || value.get<double>() == 0.0 || !std::isfinite(value.get<double>()))
                throw PresetError(file, prefix + key, "expected a finite non-zero number, found " + value.dump());
            const nlohmann::json w = weights.value(key, nlohmann::json(1.0));
            if (!w.is_number() || w.get<double>() <= 0.0) throw PresetError(file, prefix + "weights." + key, "expected a positive number, found " + w.dump());
            out.push_back({key, value.get<double>(), w.get<double>(), test});
        }
    };
    read_section(d, "");
    for (const char* test : {"traction", "compression"}) {
        if (!d.contains(test)) continue;
        if (!d[test].is_object()) throw PresetError(file, test, "expected an object of result.json keys and values, found " + d[test].dump());
        read_section(d[test], test);
    }
    if (out.empty()) throw PresetError(file, "", "expected at least one metric");
    return out;
}


DataStart start_from_data(const std::vector<CurvePoint>& target, const std::vector<MetricTarget>& metrics) {
    DataStart start;
    for (const MetricTarget& m : metrics) {
        if (m.key == "peak_stress_pa" && m.value > 0.0 && !m.test.empty()) start.other_peak = m.value;
        if (!m.test.empty()) continue;
        if (m.key == "young_modulus_pa" && m.value > 0.0) start.modulus = m.value;
        if (m.key == "peak_stress_pa" && m.value > 0.0) start.peak = m.value;
    }
    if (target.empty()) return start;
    const auto peak = std::max_element(target.begin(), target.end(), [](const CurvePoint& a, const CurvePoint& b) { return a.stress < b.stress; });
    if (peak->stress > 0.0) start.peak = peak->stress;
    std::vector<double> strain, stress;
    for (auto p = target.begin(); p <= peak; ++p)
        if (p->stress <= 0.4 * peak->stress) {
            strain.push_back(p->strain);
            stress.push_back(p->stress);
        }
    if (const std::optional<double> slope = sim::least_squares_slope(strain, stress); slope && *slope > 0.0) start.modulus = *slope;
    return start;
}

Scenario scaled_to_data(const Scenario& base, const DataStart& data) {
    const std::string origin = "the calibration's start from the data";
    if (fits_packing(base)) {
        const ModelCurve own = run_model(base);
        const double r = data.modulus && own.metrics.young_modulus ? *data.modulus / *own.metrics.young_modulus : 1.0;
        const double s = data.peak && own.metrics.peak_stress > 0.0 ? *data.peak / own.metrics.peak_stress : 1.0;
        return assigned(base, scaled_contact_law(base, {r, s, s / r}, origin));
    }
    const sim::ContactParams& c = base.material.contact;
    const bool tension = loading_sign(base) > 0.0;
    const sim::PlasticFunction& h = tension ? c.tension : c.compression;
    const double strength = tension ? c.tension_strength : c.compression_strength;
    const double r = data.modulus ? *data.modulus / c.normal_modulus : 1.0;
    const double own_peak = strength + sim::plastic_function(h, 0.0);
    const double s = data.peak && own_peak > 0.0 ? *data.peak / own_peak : 1.0;
    const std::string branch = tension ? "material.tension." : "material.compression.";
    const auto in = [](const Parameter& p, const std::string& block) { return p.path.rfind(block, 0) == 0; };
    // The law moved onto the data's modulus and peak: the element's moduli and cut-offs and the
    // loaded branch (what the curve shows of it); cohesion and the other branches as they were.
    std::vector<Assignment> changes = scaled_contact_law(base, {r, s, s / r}, origin, [&](const Parameter& p) {
        const bool element = p.path.find('.', std::string("material.").size()) == std::string::npos;
        return in(p, branch) || (element && p.scale != LawScale::stress);
    });
    const sim::PlasticFunction& other = tension ? c.compression : c.tension;
    const double other_strength = tension ? c.compression_strength : c.tension_strength;
    const double other_own_peak = other_strength + sim::plastic_function(other, 0.0);
    if (data.other_peak && other_own_peak > 0.0) {
        // The other branch's peak level alone (its strength, b1 and b3).
        const std::string o = tension ? "material.compression." : "material.tension.";
        const std::vector<Assignment> other_peak = scaled_contact_law(base, {1.0, *data.other_peak / other_own_peak, 1.0}, origin,
                                                                      [&](const Parameter& p) { return in(p, o) && p.scale == LawScale::stress; });
        changes.insert(changes.end(), other_peak.begin(), other_peak.end());
    }
    return assigned(base, changes);
}

Scenario in_test(const Scenario& base, const std::string& test, double max_strain) {
    const std::string origin = "the calibration's " + test + " test";
    // A packing keeps its stop rule (with_values) and its own time stepping.
    if (fits_packing(base)) return assigned(base, {{"test.kind", test, origin}, {"test.max_strain", max_strain, origin}});
    // As many steps as the base's test takes to its own end.
    const double increment = base.test.protocol.strain_increment * max_strain / base.test.protocol.max_strain;
    return assigned(base, {{"test.kind", test, origin}, {"test.max_strain", max_strain, origin}, {"test.strain_increment", increment, origin},
                           {"test.stop_fraction", 0, origin}});
}

std::vector<std::string> default_free_paths(const Scenario& base, const std::vector<MetricTarget>& metrics) {
    const bool tension = loading_sign(base) > 0.0;
    const bool joint = std::any_of(metrics.begin(), metrics.end(), [](const MetricTarget& m) { return !m.test.empty(); });
    // A packing's lateral strain is set by its contacts' shear over normal stiffness.
    const bool lateral = std::any_of(metrics.begin(), metrics.end(), [](const MetricTarget& m) { return m.test.empty() && m.key == "poisson_ratio"; });
    if (fits_packing(base) && base.material.law == sim::LawKind::parallel_bond) {
        std::vector<std::string> paths = {"material.parallel_bond.contact_modulus", "material.parallel_bond.bond_modulus",
                                          "material.parallel_bond.tensile_strength.mean", "material.parallel_bond.shear_strength.mean"};
        if (lateral) paths.insert(paths.end(), {"material.parallel_bond.stiffness_ratio", "material.parallel_bond.bond_stiffness_ratio"});
        return paths;
    }
    if (fits_packing(base)) {
        // On a packing the paper's law fails where its contacts open or slide: compression loads
        // inclined contacts in shear, whose limit starts at the cohesion.
        std::vector<std::string> paths = {"material.normal_modulus", "material.tension.strength"};
        if (!tension || joint) paths.push_back("material.cohesion");
        if (lateral) paths.push_back("material.tangential_modulus");
        return paths;
    }
    std::vector<std::string> paths = {"material.normal_modulus"};
    for (bool in_tension : {tension, !tension}) {
        if (in_tension != tension && !joint) break;
        const std::string branch = in_tension ? "material.tension." : "material.compression.";
        const sim::PlasticFunction& h = in_tension ? base.material.contact.tension : base.material.contact.compression;
        // σ sets the residual level and b1 the peak above it (σ + b3 is all the curve sees of b3);
        // the hyperbolic part's b1 and b4 where the preset has one, its linear softening b2 where it has one.
        paths.push_back(branch + "strength");
        if (h.b1 != 0.0) paths.push_back(branch + "b1");
        if (h.b2 != 0.0) paths.push_back(branch + "b2");
        if (h.b1 != 0.0) paths.push_back(branch + "b4");
    }
    return paths;
}

std::vector<FreeParameter> free_parameters(const Scenario& base, const std::vector<std::string>& given, const std::vector<MetricTarget>& metrics) {
    std::vector<FreeParameter> free;
    for (const std::string& entry : given.empty() ? default_free_paths(base, metrics) : given) {
        const std::size_t eq = entry.find('=');
        const std::string path = entry.substr(0, eq);
        const std::string where = "--free " + entry;
        const Parameter& p = parameter(path, where);
        const std::optional<double> preset = p.type == ParameterType::number && p.value ? p.value(base) : std::nullopt;
        if (!preset) throw PresetError(where, path, "expected a numeric field of this preset, found " + p.expected());
        const double v = *preset;
        if (eq == std::string::npos) {
            if (v == 0.0)
                throw PresetError(where, path, "is 0 in the preset: give bounds (" + path + "=LOW:HIGH) or start it off zero");
            // A decay exponent spans decades across rocks (the paper's b4 from 0 to −9000); the
            // moduli and strengths are already the data's.
            const bool exponent = p.scale == LawScale::decay;
            const bool from_data = path == "material.normal_modulus" || path == "material.tension.strength" || path == "material.compression.strength" ||
                                   (path.rfind("material.parallel_bond.", 0) == 0 && p.scale != LawScale::kept);
            const double factor = exponent ? 10.0 : from_data ? 3.0 : 2.0;
            free.push_back({path, v, std::max(p.range.min, std::min(v / factor, v * factor)), std::min(p.range.max, std::max(v / factor, v * factor))});
            continue;
        }
        double low = 0.0, high = 0.0;
        char rest = 0;
        if (std::sscanf(entry.c_str() + eq + 1, "%lf:%lf%c", &low, &high, &rest) != 2 || !std::isfinite(low) || !std::isfinite(high) || low >= high)
            throw PresetError(where, path, "expected bounds LOW:HIGH with LOW < HIGH, e.g. " + path + "=-9000:-1000");
        if (!p.range.contains(low) || !p.range.contains(high))
            throw PresetError(where, path, "expected bounds within " + p.expected() + ", found " + format_number(low) + ":" + format_number(high));
        if (v < low || v > high)
            throw PresetError(where, path, "the start " + format_number(v) + " (the preset's value moved onto the data's modulus and peak) is outside " +
                                               format_number(low) + ":" + format_number(high));
        free.push_back({path, v, low, high, true});
    }
    return free;
}

double model_misfit(const Scenario& scenario, const std::vector<CurvePoint>& target, std::vector<double>* fitted,
                    const std::vector<MetricTarget>& metrics, std::vector<double>* metric_values, double* curve_rms) {
    const ModelCurve run = run_model(scenario);
    const std::vector<CurvePoint>& rows = run.rows;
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
        const std::optional<double> v = model_metric(run, m.key);
        if (metric_values) metric_values->push_back(v.value_or(std::numeric_limits<double>::quiet_NaN()));
        const double error = v ? 100.0 * (*v - m.value) / m.value : 1000.0;
        objective += m.weight * error * error;
    }
    return std::sqrt(objective);
}

const char* optimizer_name(Optimizer optimizer) {
    switch (optimizer) {
    case Optimizer::nelder_mead: return "nelder_mead";
    case Optimizer::bobyqa: return "bobyqa";
    case Optimizer::sbplx: return "sbplx";
    case Optimizer::all: return "all";
    }
    return "";
}

Optimizer optimizer_named(const std::string& name) {
    for (Optimizer o : {Optimizer::nelder_mead, Optimizer::bobyqa, Optimizer::sbplx, Optimizer::all})
        if (name == optimizer_name(o)) return o;
    throw PresetError("--optimizer " + name, "", "expected all, nelder_mead, bobyqa or sbplx");
}

namespace {

// Nelder–Mead (reflection 1, expansion 2, contraction ½, shrink ½) from a simplex of `size`
// along each axis; returns the best vertex and its value.
std::pair<std::vector<double>, double> nelder_mead(const std::function<double(const std::vector<double>&)>& f, const std::vector<double>& best,
                                                   double best_value, double size, const std::function<bool()>& spent) {
    const std::size_t n = best.size();
    std::vector<std::vector<double>> simplex(n + 1, best);
    std::vector<double> value(n + 1, best_value);
    for (std::size_t k = 0; k < n; ++k) {
        simplex[k + 1][k] += best[k] + size <= 1.0 ? size : -size;
        value[k + 1] = f(simplex[k + 1]);
    }
    for (int iteration = 0; iteration < 400 && !spent(); ++iteration) {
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
        const double fr = f(reflected);
        if (fr < value[lo]) {
            const std::vector<double> expanded = along(-2.0);
            const double fe = f(expanded);
            if (fe < fr) { simplex[hi] = expanded; value[hi] = fe; }
            else { simplex[hi] = reflected; value[hi] = fr; }
        } else if (fr < value[second]) {
            simplex[hi] = reflected;
            value[hi] = fr;
        } else {
            const std::vector<double> contracted = along(fr < value[hi] ? -0.5 : 0.5);
            const double fc = f(contracted);
            if (fc < std::min(fr, value[hi])) {
                simplex[hi] = contracted;
                value[hi] = fc;
            } else {
                for (std::size_t v = 0; v <= n; ++v) {
                    if (v == lo) continue;
                    for (std::size_t k = 0; k < n; ++k) simplex[v][k] = simplex[lo][k] + 0.5 * (simplex[v][k] - simplex[lo][k]);
                    value[v] = f(simplex[v]);
                }
            }
        }
    }
    const std::size_t lo = std::size_t(std::min_element(value.begin(), value.end()) - value.begin());
    return {simplex[lo], value[lo]};
}

// One NLopt local search from `best` with initial steps `size`, in the unit box.
std::pair<std::vector<double>, double> nlopt_search(const std::function<double(const std::vector<double>&)>& f, std::vector<double> best,
                                                    double best_value, double size, Optimizer optimizer, int evaluations_left) {
    const unsigned n = unsigned(best.size());
    nlopt::opt opt(optimizer == Optimizer::bobyqa ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX, n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    // The searches build models of the objective: a refused point counts as a large finite misfit.
    using Objective = std::function<double(const std::vector<double>&)>;
    opt.set_min_objective(
        [](unsigned size, const double* x, double*, void* data) {
            const double v = (*static_cast<const Objective*>(data))(std::vector<double>(x, x + size));
            return std::isfinite(v) ? v : 1e6;
        },
        const_cast<Objective*>(&f));
    std::vector<double> step(n);
    for (unsigned k = 0; k < n; ++k) step[k] = best[k] + size <= 1.0 ? size : -size;
    opt.set_initial_step(step);
    opt.set_xtol_abs(1e-7);
    opt.set_ftol_rel(1e-10);
    opt.set_maxeval(std::max(1, evaluations_left));
    double value = best_value;
    std::vector<double> x = best;
    try {
        opt.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {  // a normal end: keep the best seen (a model run's error goes on up, as under Nelder–Mead)
        value = f(x);
    }
    return value < best_value ? std::pair{x, value} : std::pair{best, best_value};
}

}  // namespace

UnitBoxMinimum minimize_in_unit_box(const std::function<double(const std::vector<double>&)>& objective, std::vector<double> start,
                                    Optimizer optimizer, int max_evaluations, int& evaluations) {
    if (optimizer == Optimizer::all) {
        UnitBoxMinimum best;
        double best_value = std::numeric_limits<double>::infinity();
        for (Optimizer o : {Optimizer::nelder_mead, Optimizer::bobyqa, Optimizer::sbplx}) {
            int used = 0;
            UnitBoxMinimum found = minimize_in_unit_box(objective, start, o, max_evaluations, used);
            evaluations += used + 1;
            if (const double value = objective(found.point); value < best_value) {
                best = std::move(found);  // the winner's budget: another search may have run out beside it
                best_value = value;
            }
        }
        return best;
    }
    const auto f = [&](const std::vector<double>& u) {
        ++evaluations;
        return objective(u);
    };
    UnitBoxMinimum best{std::move(start), false};
    double best_value = f(best.point);
    double size = 0.2;
    for (; size > 1e-4 && evaluations < max_evaluations; size *= 0.5) {
        auto [point, value] = optimizer == Optimizer::nelder_mead
                                  ? nelder_mead(f, best.point, best_value, size, [&] { return evaluations >= max_evaluations; })
                                  : nlopt_search(f, best.point, best_value, size, optimizer, max_evaluations - evaluations);
        if (value < best_value) {
            best.point = std::move(point);
            best_value = value;
        }
    }
    best.budget_spent = size > 1e-4;
    return best;
}

std::vector<std::string> widen_ended_bounds(std::vector<FreeParameter>& free, const std::vector<double>& values) {
    std::vector<std::string> widened;
    for (std::size_t k = 0; k < free.size(); ++k) {
        FreeParameter& p = free[k];
        const double span = p.upper - p.lower, margin = 1e-3 * span;
        const bool low = values[k] <= p.lower + margin, high = values[k] >= p.upper - margin;
        if (p.bounds_given || (!low && !high)) continue;
        // Within the range, inside an open end of it by a millionth of the span.
        const Range& range = parameter(p.path, "--free " + p.path).range;
        const double was = low ? p.lower : p.upper;
        if (low) p.lower = std::max(range.min_exclusive ? range.min + 1e-6 * span : range.min, p.lower - 2.0 * span);
        else p.upper = std::min(range.max_exclusive ? range.max - 1e-6 * span : range.max, p.upper + 2.0 * span);
        if ((low ? p.lower : p.upper) == was) continue;  // at the range already
        widened.push_back(p.path + " ended on its " + (low ? "lower" : "upper") + " bound " + format_number(was, "%.6g") + ": widened to " +
                          format_number(p.lower, "%.6g") + ":" + format_number(p.upper, "%.6g") + " and fitted again from there");
    }
    return widened;
}

std::vector<std::string> bound_warnings(const std::vector<FreeParameter>& free, const std::vector<double>& values) {
    std::vector<std::string> warnings;
    for (std::size_t k = 0; k < free.size(); ++k) {
        const FreeParameter& p = free[k];
        const double margin = 1e-3 * (p.upper - p.lower);
        const bool low = values[k] <= p.lower + margin, high = values[k] >= p.upper - margin;
        if (!low && !high) continue;
        warnings.push_back(p.path + " ended on its " + (low ? "lower" : "upper") + " bound " + format_number(low ? p.lower : p.upper, "%.6g") +
                           " (bounds " + format_number(p.lower, "%.6g") + ":" + format_number(p.upper, "%.6g") +
                           "): the best fit may lie beyond it; widen it with --free " + p.path + "=LOW:HIGH");
    }
    return warnings;
}

std::vector<std::string> fit_warnings(const std::vector<FreeParameter>& free, const ModelFit& fit, int max_runs) {
    std::vector<std::string> warnings = bound_warnings(free, fit.values);
    if (fit.budget_spent)
        warnings.push_back("the search stopped on its budget of " + std::to_string(max_runs) + " model runs before it converged (" +
                           std::to_string(fit.evaluations) + " runs in all): a larger budget may fit closer");
    return warnings;
}

ModelFit fit_model(const Scenario& base, const std::vector<CurvePoint>& target, const std::vector<FreeParameter>& free,
                        const std::vector<MetricTarget>& metrics, int max_evaluations, Optimizer optimizer) {
    const auto start = std::chrono::steady_clock::now();
    const std::size_t n = free.size();
    // Without a curve the model runs its preset's strain range.
    double max_strain = target.empty() ? preset_max_strain(base) / 1.001 : 0.0;
    for (const CurvePoint& p : target) max_strain = std::max(max_strain, std::abs(p.strain));
    ModelFit fit;
    const auto to_values = [&](const std::vector<double>& u) {
        std::vector<double> v(n);
        for (std::size_t k = 0; k < n; ++k) v[k] = free[k].lower + std::clamp(u[k], 0.0, 1.0) * (free[k].upper - free[k].lower);
        return v;
    };
    // A joint calibration's metrics of the other sense: the same material in that test, run to
    // three times its target peak's strain (at the base's E_n).
    std::vector<MetricTarget> own, other;
    std::string other_test;
    // (A packing runs the other test to its preset's strain, its stop rule ending it.)
    double other_max_strain = preset_max_strain(base);
    for (const MetricTarget& m : metrics) {
        (m.test.empty() ? own : other).push_back(m);
        if (m.test.empty()) continue;
        other_test = m.test;
        if (m.key == "peak_stress_pa" && !fits_packing(base)) other_max_strain = 3.0 * std::abs(m.value) / base.material.contact.normal_modulus;
    }
    const auto evaluate = [&](const std::vector<double>& values, ModelFit* out) {
        const Scenario s = with_values(base, free, values, 1.001 * max_strain);
        std::vector<double> own_values, other_values;
        const double a = model_misfit(s, target, out ? &out->fitted_stress : nullptr, own, &own_values, out ? &out->rms_pct_of_peak : nullptr);
        const double b = other.empty() ? 0.0 : model_misfit(in_test(s, other_test, other_max_strain), {}, nullptr, other, &other_values);
        if (out) {  // the metrics' values in their order in `metrics`
            out->metric_values.clear();
            std::size_t i = 0, j = 0;
            for (const MetricTarget& m : metrics) out->metric_values.push_back(m.test.empty() ? own_values[i++] : other_values[j++]);
        }
        return std::sqrt(a * a + b * b);
    };
    const auto misfit = [&](const std::vector<double>& u) {
        try {
            return evaluate(to_values(u), nullptr);
        } catch (const PresetError&) {
            return std::numeric_limits<double>::infinity();  // outside what the preset rules allow
        }
    };
    std::vector<double> start_point(n);
    for (std::size_t k = 0; k < n; ++k) start_point[k] = (free[k].start - free[k].lower) / (free[k].upper - free[k].lower);
    const UnitBoxMinimum best = minimize_in_unit_box(misfit, start_point, optimizer, max_evaluations, fit.evaluations);
    fit.budget_spent = best.budget_spent;
    fit.values = to_values(best.point);
    fit.objective = evaluate(fit.values, &fit);
    fit.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return fit;
}

WideningFit fit_widening(const Scenario& start, const std::vector<CurvePoint>& target, std::vector<FreeParameter> free,
                         const std::vector<MetricTarget>& metrics, int max_evaluations, Optimizer optimizer,
                         const std::function<void(const std::string&)>& note) {
    WideningFit r{fit_model(start, target, free, metrics, max_evaluations, optimizer), std::move(free), {}};
    for (int round = 0; round < 4; ++round) {
        const std::vector<std::string> widened = widen_ended_bounds(r.free, r.fit.values);
        if (widened.empty()) break;
        for (const std::string& w : widened)
            if (note) note(w);
        r.widened.insert(r.widened.end(), widened.begin(), widened.end());
        std::vector<FreeParameter> from_fit = r.free;
        for (std::size_t k = 0; k < from_fit.size(); ++k) from_fit[k].start = r.fit.values[k];
        const ModelFit before = r.fit;
        r.fit = fit_model(start, target, from_fit, metrics, max_evaluations, optimizer);
        r.fit.evaluations += before.evaluations;
        r.fit.wall_time_s += before.wall_time_s;
    }
    return r;
}

}  // namespace rockdem::workbench
