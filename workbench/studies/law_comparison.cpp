#include "workbench/studies/law_comparison.h"

#include "render/png.h"
#include "workbench/output/figures.h"
#include "workbench/output/report.h"
#include "workbench/output/run_folder.h"
#include "workbench/preset/preset_reader.h"
#include "workbench/preset/scenario_reader.h"
#include "workbench/studies/calibration.h"
#include "workbench/studies/envelope.h"
#include "workbench/studies/study.h"
#include "workbench/system/formatting.h"
#include "workbench/system/output_files.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <stdexcept>

namespace rockdem::workbench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string origin = "the laws' comparison";

// The fit's targets: the rock's compression section is the base's own test (its E and σ_c),
// its traction section the other sense (σ_t).
std::vector<MetricTarget> rock_targets(const ComparedRock& rock) {
    std::vector<MetricTarget> metrics = read_metric_targets(rock.metrics);
    for (MetricTarget& m : metrics)
        if (m.test == "compression") m.test.clear();
    return metrics;
}

double target_of(const std::vector<MetricTarget>& metrics, const std::string& test, const std::string& key) {
    for (const MetricTarget& m : metrics)
        if (m.test == test && m.key == key) return m.value;
    return 0.0;
}

json specimen_of(const Scenario& s) { return json::parse(s.document_text()).value("specimen", json::object()); }

std::string law_folder(std::size_t rock, std::size_t law) { return "rock_" + std::to_string(rock) + "/law_" + std::to_string(law); }

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// The images side by side, each row the tallest of its images, on white.
render::Image side_by_side(const std::vector<std::vector<render::Image>>& rows) {
    int width = 0, height = 0;
    for (const auto& row : rows) {
        int w = 0, h = 0;
        for (const render::Image& image : row) {
            w += image.width;
            h = std::max(h, image.height);
        }
        width = std::max(width, w);
        height += h;
    }
    render::Image out{width, height, std::vector<std::uint8_t>(std::size_t(width) * std::size_t(height) * 4, 255)};
    int top = 0;
    for (const auto& row : rows) {
        int left = 0, h = 0;
        for (const render::Image& image : row) {
            for (int y = 0; y < image.height; ++y)
                std::memcpy(&out.rgba[(std::size_t(top + y) * std::size_t(width) + std::size_t(left)) * 4],
                            &image.rgba[std::size_t(y) * std::size_t(image.width) * 4], std::size_t(image.width) * 4);
            left += image.width;
            h = std::max(h, image.height);
        }
        top += h;
    }
    return out;
}

// One run into its own folder, as `rockdem run` writes it.
RunOutcome run_in(const Scenario& scenario, const fs::path& folder) {
    fs::create_directories(folder);
    return run_into(scenario, folder, true);
}

render::Image read_png(const fs::path& file) { return render::decode_png(read_text_file(file.string(), "a picture of the study")); }

std::string mpa(const std::optional<double>& v) { return v ? format_number(*v / 1e6, "%.4g") + " MPa" : "—"; }
std::string gpa(const std::optional<double>& v) { return v ? format_number(*v / 1e9, "%.4g") + " GPa" : "—"; }
std::string plain(const std::optional<double>& v, const char* format = "%.3g") { return v ? format_number(*v, format) : "—"; }
std::string error_pct(const std::optional<double>& v, double target) {
    return v && target != 0.0 ? " (" + format_number(100.0 * (*v / target - 1.0), "%+.1f") + " %)" : "";
}

}  // namespace

std::optional<double> LawOnRock::strength_ratio() const {
    if (!compressive_strength || !tensile_strength || *tensile_strength <= 0.0) return std::nullopt;
    return *compressive_strength / *tensile_strength;
}

std::string study_kind(const std::string& file) {
    const json document = parse_json(file, read_text_file(file, "the study file"));
    if (!document.is_object() || !document.contains("kind")) return "grid";
    const json& kind = document["kind"];
    if (!kind.is_string() || (kind != "grid" && kind != "laws"))
        throw PresetError(file, "kind", "expected \"grid\" or \"laws\", found " + describe_json(kind));
    return kind.get<std::string>();
}

LawComparison load_law_comparison(const std::string& file, const std::vector<Assignment>& changes) {
    const json document = parse_json(file, read_text_file(file, "the study file"));
    const ObjectReader top(file, document, "");
    LawComparison study;
    study.file = file;
    study.name = top.text("name");
    study.description = top.text_or("description", "");
    top.choice("kind", {"laws"});
    const fs::path folder = fs::path(file).parent_path();
    const auto file_at = [&](const ObjectReader& r, const std::string& key, const std::string& what) {
        const std::string path = (folder / r.text(key)).lexically_normal().string();
        std::error_code unreadable;
        if (!fs::is_regular_file(path, unreadable)) r.fail(key, "expected " + what + ", found no file at " + path);
        return path;
    };
    for (const ObjectReader& l : top.objects("laws")) {
        study.laws.push_back({l.text("label"), file_at(l, "preset", "a preset file")});
        l.finish();
    }
    if (study.laws.size() < 2) top.fail("laws", "expected at least two {\"label\": …, \"preset\": …} to set side by side");
    for (const ObjectReader& r : top.objects("rocks")) {
        ComparedRock rock{r.text("label"), file_at(r, "metrics", "a metrics file"), {}, {}};
        if (r.has("laboratory")) {
            const ObjectReader lab = r.object("laboratory");
            if (lab.has("poisson_ratio")) rock.poisson_ratio = lab.number("poisson_ratio", Range::between(0.0, 0.5, ""));
            if (lab.has("brazilian_strength_pa")) rock.brazilian_strength = lab.number("brazilian_strength_pa", Range::positive("Pa"));
            lab.finish();
        }
        // The fit needs E and σ_c of compression and σ_t of traction.
        const std::vector<MetricTarget> metrics = rock_targets(rock);
        for (const auto& [test, key] : {std::pair<std::string, std::string>{"", "young_modulus_pa"}, {"", "peak_stress_pa"}, {"traction", "peak_stress_pa"}})
            if (target_of(metrics, test, key) <= 0.0)
                throw PresetError(rock.metrics, (test.empty() ? "compression." : test + ".") + key,
                                  "expected a positive value: the laws are fitted to compression's E and peak and traction's peak");
        r.finish();
        study.rocks.push_back(rock);
    }
    if (study.rocks.empty()) top.fail("rocks", "expected at least one {\"label\": …, \"metrics\": …}");
    study.confining_fractions = top.numbers_or("confining_fractions", Range::between(0.0, 1.0, ""));
    if (study.confining_fractions.size() < 2)
        top.fail("confining_fractions", "expected two or more fractions of σ_c for the biaxial runs' σ3, e.g. [0.0005, 0.05, 0.1, 0.15]");
    study.max_runs = int(top.integer_or("max_runs", study.max_runs, 1, 100000));
    study.changes = study_changes(top, file, changes);
    top.finish();
    // Every law on one packing, in compression: the rocks' σ_c is its own test.
    json specimen;
    for (const ComparedLaw& law : study.laws) {
        const Scenario s = load_scenario(law.preset, study.changes);
        if (!s.specimen.is_assembly() || s.test.kind != TestKind::compression)
            throw PresetError(law.preset, "test.kind", "expected a packing preset in compression, found " + kind_name(s.specimen.kind) + " " + kind_name(s.test.kind));
        if (specimen.is_null()) specimen = specimen_of(s);
        else if (specimen_of(s) != specimen)
            throw PresetError(law.preset, "specimen", "expected the same packing as " + study.laws.front().preset + " (the laws are compared on one packing), found " +
                                                          specimen_of(s).dump());
    }
    return study;
}

std::vector<LawOnRock> run_law_comparison(const LawComparison& study, const fs::path& folder, bool quiet) {
    std::vector<LawOnRock> rows;
    for (std::size_t k = 0; k < study.rocks.size(); ++k) {
        const ComparedRock& rock = study.rocks[k];
        const std::vector<MetricTarget> metrics = rock_targets(rock);
        std::vector<RunOutcome> compression, traction;
        for (std::size_t j = 0; j < study.laws.size(); ++j) {
            const ComparedLaw& law = study.laws[j];
            if (!quiet) std::cout << rock.label << ", " << law.label << ": calibrating" << std::endl;
            const fs::path out = folder / law_folder(k, j);
            fs::create_directories(out);
            const Scenario base = load_scenario(law.preset, study.changes);
            const Scenario start = scaled_to_data(base, start_from_data({}, metrics));
            const WideningFit w = fit_widening(start, {}, free_parameters(start, {}, metrics), metrics, study.max_runs, Optimizer::nelder_mead);
            std::vector<Assignment> fitted;
            json fit = {{"objective", w.fit.objective}, {"evaluations", w.fit.evaluations}, {"wall_time_s", w.fit.wall_time_s},
                        {"fitted", json::object()}, {"bounds", json::object()}, {"widened", w.widened}, {"metrics", json::array()}};
            for (std::size_t p = 0; p < w.free.size(); ++p) {
                fitted.push_back({w.free[p].path, w.fit.values[p], "the fit"});
                fit["fitted"][w.free[p].path] = w.fit.values[p];
                fit["bounds"][w.free[p].path] = {w.free[p].lower, w.free[p].upper};
            }
            for (std::size_t m = 0; m < metrics.size(); ++m)
                fit["metrics"].push_back({{"key", metrics[m].label()}, {"target", metrics[m].value}, {"model", w.fit.metric_values[m]}});
            LawOnRock row;
            row.rock = rock.label;
            row.law = law.label;
            row.objective = w.fit.objective;
            row.evaluations = w.fit.evaluations;
            row.warnings = fit_warnings(w.free, w.fit, study.max_runs);
            fit["warnings"] = row.warnings;
            row.target_modulus = target_of(metrics, "", "young_modulus_pa");
            row.target_compressive = target_of(metrics, "", "peak_stress_pa");
            row.target_tensile = target_of(metrics, "traction", "peak_stress_pa");
            fitted.push_back({"material.rock", rock.label + " (" + law.label + ")", origin});  // what the pictures and reports name
            const Scenario calibrated = assigned(start, fitted);
            const fs::path calibrated_file = out / "calibrated.json";
            write_file_atomically(calibrated_file, calibrated.document_text() + "\n");
            write_file_atomically(out / "fit.json", fit.dump(2) + "\n");

            if (!quiet) std::cout << "  the calibrated packing in compression, traction, the Brazilian disc and biaxial compression" << std::endl;
            const RunOutcome c = run_in(calibrated, out / "compression");
            row.modulus = c.summary.measures.value("young_modulus_pa");
            row.poisson_ratio = c.summary.measures.poisson_ratio;
            row.compressive_strength = c.summary.measures.curve.peak_stress;
            row.post_peak_drop = c.summary.measures.value("post_peak_drop_fraction");
            const RunOutcome t = run_in(assigned(calibrated, {{"test.kind", "traction", origin}}), out / "traction");
            row.tensile_strength = t.summary.measures.curve.peak_stress;
            // The disc from a square footprint of the packing (its columns as many as its rows).
            const RunOutcome b =
                run_in(assigned(calibrated, {{"test.kind", "brazilian", origin}, {"specimen.columns", calibrated.specimen.rows, origin}}), out / "brazilian");
            if (b.summary.brazilian) row.brazilian_strength = b.summary.brazilian->strength;
            json confining = json::array();
            for (double f : study.confining_fractions) confining.push_back(f * row.target_compressive);
            // (The implicit solver has no force-controlled sides: the biaxial runs are explicit.)
            const std::vector<Assignment> biaxial = {{"test.kind", "biaxial", origin}, {"test.confining", confining, origin}, {"solver.kind", "explicit", origin}};
            try {
                const Envelope e = run_envelope(load_scenario(calibrated_file.string(), biaxial), calibrated_file.string(), biaxial, out / "biaxial", true);
                row.cohesion = e.mohr_coulomb.cohesion;
                row.friction_angle_deg = e.mohr_coulomb.friction_angle_deg;
                if (e.hoek_brown) {
                    row.hoek_brown_m = e.hoek_brown->m;
                    row.hoek_brown_sigma_ci = e.hoek_brown->sigma_ci;
                }
            } catch (const std::invalid_argument& no_envelope) {  // fewer than two runs peaked
                row.warnings.push_back(std::string("biaxial: ") + no_envelope.what());
            }
            compression.push_back(c);
            traction.push_back(t);
            rows.push_back(row);
        }

        // The laws' curves over each other, the laboratory's strengths as levels.
        render::PlotSpec in_compression{rock.label + ": uniaxial compression", "axial strain (‰)", "compressive stress (MPa)"};
        render::PlotSpec in_traction{rock.label + ": uniaxial traction", "axial strain (‰)", "tensile stress (MPa)"};
        for (std::size_t j = 0; j < study.laws.size(); ++j) {
            in_compression.series.push_back(series_of(study.laws[j].label, compression[j].curve.x, compression[j].curve.y, j));
            in_traction.series.push_back(series_of(study.laws[j].label, traction[j].curve.x, traction[j].curve.y, j));
        }
        in_compression.levels.push_back({target_of(metrics, "", "peak_stress_pa") / 1e6, "laboratory σ_c"});
        in_traction.levels.push_back({target_of(metrics, "traction", "peak_stress_pa") / 1e6, "laboratory σ_t"});
        const Scenario first = load_scenario(study.laws.front().preset, study.changes);
        write_plots(folder / ("curves_" + std::to_string(k) + ".png"), {in_compression, in_traction}, first.output.frame_width, first.output.frame_height);
        // The crack patterns: each law's compression and Brazilian disc at their ends.
        std::vector<std::vector<render::Image>> pictures(2);
        for (std::size_t j = 0; j < study.laws.size(); ++j) {
            pictures[0].push_back(read_png(folder / law_folder(k, j) / "compression" / "key_final.png"));
            pictures[1].push_back(read_png(folder / law_folder(k, j) / "brazilian" / "key_final.png"));
        }
        write_file_atomically(folder / ("cracks_" + std::to_string(k) + ".png"), render::encode_png(side_by_side(pictures)));
    }

    std::string csv = "rock,law,fit_objective,evaluations,young_modulus_pa,young_modulus_target_pa,poisson_ratio,compressive_strength_pa,"
                      "compressive_strength_target_pa,tensile_strength_pa,tensile_strength_target_pa,brazilian_strength_pa,strength_ratio,"
                      "cohesion_pa,friction_angle_deg,hoek_brown_m,hoek_brown_sigma_ci_pa,post_peak_drop_fraction\n";
    const auto cell = [](const std::optional<double>& v) { return v ? format_number(*v) : std::string(); };
    json result = {{"name", study.name}, {"file", study.file}, {"rows", json::array()}};
    for (const LawOnRock& r : rows) {
        csv += "\"" + r.rock + "\",\"" + r.law + "\"," + format_number(r.objective) + "," + std::to_string(r.evaluations);
        for (const std::optional<double>& v : {r.modulus, std::optional(r.target_modulus), r.poisson_ratio, r.compressive_strength, std::optional(r.target_compressive),
                                               r.tensile_strength, std::optional(r.target_tensile), r.brazilian_strength, r.strength_ratio(), r.cohesion,
                                               r.friction_angle_deg, r.hoek_brown_m, r.hoek_brown_sigma_ci, r.post_peak_drop})
            csv += "," + cell(v);
        csv += "\n";
        result["rows"].push_back({{"rock", r.rock}, {"law", r.law}, {"fit_objective", r.objective}, {"evaluations", r.evaluations},
                                  {"warnings", r.warnings}, {"young_modulus_pa", optional_json(r.modulus)},
                                  {"young_modulus_target_pa", r.target_modulus}, {"poisson_ratio", optional_json(r.poisson_ratio)},
                                  {"compressive_strength_pa", optional_json(r.compressive_strength)},
                                  {"compressive_strength_target_pa", r.target_compressive},
                                  {"tensile_strength_pa", optional_json(r.tensile_strength)}, {"tensile_strength_target_pa", r.target_tensile},
                                  {"brazilian_strength_pa", optional_json(r.brazilian_strength)},
                                  {"strength_ratio", optional_json(r.strength_ratio())}, {"cohesion_pa", optional_json(r.cohesion)},
                                  {"friction_angle_deg", optional_json(r.friction_angle_deg)}, {"hoek_brown_m", optional_json(r.hoek_brown_m)},
                                  {"hoek_brown_sigma_ci_pa", optional_json(r.hoek_brown_sigma_ci)},
                                  {"post_peak_drop_fraction", optional_json(r.post_peak_drop)}});
    }
    write_file_atomically(folder / "laws.csv", csv);
    write_file_atomically(folder / "result.json", result.dump(2) + "\n");

    std::string html = html_page_start(study.name, study.name) + "<p>" + html_escape(study.description) + "</p>\n" +
                       "<p>Each law is fitted (Nelder–Mead, " + std::to_string(study.max_runs) +
                       " packing runs per search, bounds widened where a fit ends on one) to the rock's compression E and σ_c (and ν where its metrics give it) and traction σ_t "
                       "on the one packing, then run in compression, traction, the Brazilian disc and biaxial compression at σ3 = ";
    for (std::size_t f = 0; f < study.confining_fractions.size(); ++f)
        html += (f ? ", " : "") + format_number(study.confining_fractions[f]);
    html += " × σ_c. The ratio is σ_c / σ_t of the direct pull; the laboratory's is its σ_c over its σ_t.</p>\n";
    for (std::size_t k = 0; k < study.rocks.size(); ++k) {
        const ComparedRock& rock = study.rocks[k];
        const LawOnRock& any = rows[k * study.laws.size()];
        const double fitted_poisson = target_of(rock_targets(rock), "", "poisson_ratio");
        const std::optional<double> lab_poisson = fitted_poisson > 0.0 ? std::optional(fitted_poisson) : rock.poisson_ratio;
        html += "<h2>" + html_escape(rock.label) + "</h2>\n<table>\n<tr><th></th><th>E</th><th>ν</th><th>σ_c</th><th>σ_t (pull)</th><th>Brazilian</th>"
                "<th>σ_c / σ_t</th><th>φ (Mohr–Coulomb)</th><th>c</th><th>Hoek–Brown m</th><th>post-peak drop</th><th>fit objective (runs)</th></tr>\n";
        html += "<tr><td>laboratory</td><td>" + gpa(any.target_modulus) + "</td><td>" + plain(lab_poisson) + "</td><td>" + mpa(any.target_compressive) +
                "</td><td>" + mpa(any.target_tensile) + "</td><td>" + mpa(rock.brazilian_strength) + "</td><td>" +
                format_number(any.target_compressive / any.target_tensile, "%.3g") + "</td><td>—</td><td>—</td><td>—</td><td>—</td><td></td></tr>\n";
        for (std::size_t j = 0; j < study.laws.size(); ++j) {
            const LawOnRock& r = rows[k * study.laws.size() + j];
            html += "<tr><td><a href=\"" + law_folder(k, j) + "/compression/report.html\">" + html_escape(r.law) + "</a></td><td>" + gpa(r.modulus) +
                    error_pct(r.modulus, r.target_modulus) + "</td><td>" + plain(r.poisson_ratio) + "</td><td>" + mpa(r.compressive_strength) +
                    error_pct(r.compressive_strength, r.target_compressive) + "</td><td>" + mpa(r.tensile_strength) + error_pct(r.tensile_strength, r.target_tensile) +
                    "</td><td><a href=\"" + law_folder(k, j) + "/brazilian/report.html\">" + mpa(r.brazilian_strength) + "</a></td><td>" + plain(r.strength_ratio()) +
                    "</td><td><a href=\"" + law_folder(k, j) + "/biaxial/report.html\">" + plain(r.friction_angle_deg, "%.3g°") + "</a></td><td>" + mpa(r.cohesion) +
                    "</td><td>" + plain(r.hoek_brown_m) + "</td><td>" + plain(r.post_peak_drop, "%.2f") + "</td><td>" + format_number(r.objective, "%.3g") + " (" +
                    std::to_string(r.evaluations) + ")</td></tr>\n";
        }
        html += "</table>\n";
        for (std::size_t j = 0; j < study.laws.size(); ++j)
            for (const std::string& w : rows[k * study.laws.size() + j].warnings)
                html += "<p class=\"bad\">" + html_escape(study.laws[j].label) + ": " + html_escape(w) + "</p>\n";
        html += "<img src=\"curves_" + std::to_string(k) + ".png\" alt=\"curves\">\n<p>The crack patterns at the end: compression (top) and the "
                "Brazilian disc (bottom), the laws left to right.</p>\n<img src=\"cracks_" + std::to_string(k) + ".png\" alt=\"cracks\">\n";
    }
    html += "<p>Data: <a href=\"laws.csv\">laws.csv</a>, <a href=\"result.json\">result.json</a>; each fit's calibrated.json and fit.json beside its runs.</p>" +
            html_page_end;
    write_file_atomically(folder / "report.html", html);
    return rows;
}

}  // namespace rockdem::workbench
