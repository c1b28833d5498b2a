// `rockdem reproduce`: the paper's experiments, its checkable statements and their verdicts.
// The statements are the paper's own (quoted), the laboratory facts it says its simulations
// match, and the values its tables imply through the law (docs/model.md); each names what of
// ours it is compared with and within what. docs/reproduction.md lists them with the reasons.
#include "workbench/studies/reproduce.h"

#include "workbench/preset/preset_files.h"
#include "workbench/run/micro_run.h"
#include "workbench/system/output_files.h"
#include "workbench/preset/parameters.h"
#include "workbench/system/formatting.h"
#include "workbench/preset/scenario_reader.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <thread>

namespace rockdem::workbench {

namespace fs = std::filesystem;

bool within(const Tolerance& t, double paper, double ours) {
    if (!std::isfinite(ours)) return false;
    switch (t.kind) {
    case Tolerance::Kind::relative: return std::abs(ours - paper) <= t.value * std::abs(paper);
    case Tolerance::Kind::absolute: return std::abs(ours - paper) <= t.value;
    case Tolerance::Kind::at_most: return ours <= paper + t.value;
    case Tolerance::Kind::at_least: return ours >= paper - t.value;
    }
    return false;
}

std::string tolerance_text(const Tolerance& t, const std::string& unit) {
    const std::string u = unit.empty() ? "" : " " + unit;
    switch (t.kind) {
    case Tolerance::Kind::relative: return "±" + format_number(100.0 * t.value, "%.3g") + " %";
    case Tolerance::Kind::absolute: return "±" + format_number(t.value, "%.3g") + u;
    case Tolerance::Kind::at_most: return t.value == 0.0 ? "at most the paper's" : "at most the paper's + " + format_number(t.value, "%.3g") + u;
    case Tolerance::Kind::at_least: return t.value == 0.0 ? "at least the paper's" : "at least the paper's − " + format_number(t.value, "%.3g") + u;
    }
    return "";
}

const char* verdict_name(Verdict v) { return v == Verdict::reproduced ? "reproduced" : "differs"; }

Judgement judge(const Statement& statement, double ours) {
    Judgement j;
    j.statement = &statement;
    j.ours = ours;
    j.difference = statement.tolerance.kind == Tolerance::Kind::relative && statement.paper != 0.0
        ? 100.0 * (ours - statement.paper) / std::abs(statement.paper) : ours - statement.paper;
    j.verdict = within(statement.tolerance, statement.paper, ours) ? Verdict::reproduced : Verdict::differs;
    return j;
}

const RunOutcome& Evidence::run(const std::string& id) const {
    const auto it = runs.find(id);
    if (it == runs.end()) throw std::runtime_error("reproduce: the experiment '" + id + "' did not run");
    return it->second;
}

namespace {

const std::string origin = "rockdem reproduce";
Assignment set(const std::string& path, nlohmann::json value) { return {path, std::move(value), origin}; }

const double nan = std::numeric_limits<double>::quiet_NaN();

// Measures of configuration 0 (of the only curve of a micromodel run).
const sim::CurveMetrics& curve(const Evidence& e, const std::string& id) { return e.run(id).summary.measures.curve; }
double modulus_gpa(const Evidence& e, const std::string& id) { return curve(e, id).young_modulus.value_or(nan) / 1e9; }
double peak_mpa(const Evidence& e, const std::string& id) { return curve(e, id).peak_stress / 1e6; }
double drop_pct(const Evidence& e, const std::string& id) { return 100.0 * curve(e, id).drop_fraction.value_or(1.0); }

// A result.json key's mean over the configurations.
double mean(const Evidence& e, const std::string& id, const std::string& key) {
    const RunSummary& s = e.run(id).summary;
    const auto it = s.statistics.find(key);
    return it != s.statistics.end() ? it->second.mean : s.measures.value(key).value_or(nan);
}

// The stress after the sudden drop, % of peak, averaged over the configurations (100: no drop).
double mean_drop_pct(const Evidence& e, const std::string& id) {
    const RunSummary& s = e.run(id).summary;
    double sum = 0.0;
    for (const Measures& m : s.configurations) sum += m.curve.drop_fraction.value_or(1.0);
    return s.configurations.empty() ? drop_pct(e, id) : 100.0 * sum / double(s.configurations.size());
}

// The lowest stress a curve (‰, MPa, loading sense) reaches by a continuous decline after its
// sudden drop (or its peak, with none), % of peak: the walk stops at the next fall of over
// 5 % of peak in one row (the break).
double lowest_after_drop_pct(const render::Series& c) {
    if (c.y.empty()) return nan;
    const std::size_t peak = std::size_t(std::max_element(c.y.begin(), c.y.end()) - c.y.begin());
    const double sudden = 0.05 * c.y[peak];
    std::size_t k = peak + 1;
    while (k < c.y.size() && c.y[k - 1] - c.y[k] <= sudden) ++k;           // to the drop
    if (k < c.y.size()) ++k;                                                 // past it
    double lowest = k - 1 < c.y.size() ? c.y[k - 1] : c.y[peak];
    for (; k < c.y.size() && c.y[k - 1] - c.y[k] <= sudden; ++k) lowest = std::min(lowest, c.y[k]);
    return 100.0 * lowest / c.y[peak];
}

// Stress at `strain` (loading sense, linear between rows), MPa.
double stress_at(const MicroRun& run, double sign, double strain) {
    const std::vector<sim::MicroRow>& rows = run.curves.front().rows;
    for (std::size_t k = 1; k < rows.size(); ++k) {
        const double e0 = sign * rows[k - 1].strain, e1 = sign * rows[k].strain;
        if (e1 >= strain) {
            const double t = e1 > e0 ? (strain - e0) / (e1 - e0) : 1.0;
            return sign * (rows[k - 1].stress + t * (rows[k].stress - rows[k - 1].stress)) / 1e6;
        }
    }
    return nan;
}

const std::vector<MicroRun>& family(const Evidence& e, const std::string& name) {
    const auto it = e.families.find(name);
    if (it == e.families.end()) throw std::runtime_error("reproduce: the family '" + name + "' did not run");
    return it->second;
}

// The smallest change between successive members of f(member) (members in the family's order):
// ≥ 0 when f never falls along the family.
double smallest_rise(const std::vector<MicroRun>& members, const std::function<double(const MicroRun&)>& f) {
    double smallest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < members.size(); ++k) smallest = std::min(smallest, f(members[k]) - f(members[k - 1]));
    return members.size() < 2 ? nan : smallest;
}

// §3's curves are compression: the loading sense is −.
double residual_mpa(const MicroRun& r) { return -r.curves.front().rows.back().stress / 1e6; }
double brittleness_pct(const MicroRun& r) { return 100.0 * (1.0 - r.curves.front().metrics.drop_fraction.value_or(1.0)); }
double stress_past_peak_mpa(const MicroRun& r) { return stress_at(r, -1.0, r.curves.front().metrics.strain_at_peak + 1e-3); }

double law_value(const Scenario& s, const std::string& path) {
    const Parameter* p = find_parameter(path);
    const std::optional<double> v = p && p->value ? p->value(s) : std::nullopt;
    if (!v) throw std::runtime_error("reproduce: no value at " + path);
    return *v;
}

const std::string packing_doc = "docs/packing-results.md";
const std::string reproduction_doc = "docs/reproduction.md";

}  // namespace

const std::vector<std::string>& paper_sections() {
    static const std::vector<std::string> sections = {
        "§3 Sensitivity of the plastic function", "§4 The micromodel", "§5 Scaling laws", "§6 Regular packing", "§7 Irregular packing"};
    return sections;
}

const std::vector<Experiment>& reproduction_experiments() {
    static const std::vector<Experiment> experiments = [] {
        const std::string s3 = paper_sections()[0], s4 = paper_sections()[1], s6 = paper_sections()[3], s7 = paper_sections()[4];
        const std::vector<Assignment> size_run = {set("output.post_peak_branches", false), set("test.stop_fraction", 0.5),
                                                  set("output.frames", 0)};
        const auto sized = [&](int columns) {
            std::vector<Assignment> a = size_run;
            a.push_back(set("specimen.columns", columns));
            a.push_back(set("specimen.rows", 2 * columns));
            return a;
        };
        const std::vector<Assignment> two_configurations = {set("specimen.configurations", 2)};
        // §7 under the literal readings of ñ(σ_n) = η(c + σ_n): σ_n positive in compression (signed) or in tension (paper_sign).
        const auto read = [](const std::string& reading) {
            return std::vector<Assignment>{set("material.shear_pressure", reading), set("output.frames", 0)};
        };
        return std::vector<Experiment>{
            {"s3-sensitivity", s3, "families of b2, b1 = |b3| and b4, compression (figs. 4–8)", "ideal-material-micro-sensitivity", {}, {}},
            {"s4-akiyoshi-traction", s4, "Akiyoshi marble, traction (fig. 9, table 1)", "akiyoshi-marble-micro-traction", {}, {}},
            {"s4-akiyoshi-compression", s4, "Akiyoshi marble, compression (fig. 10, table 1)", "akiyoshi-marble-micro-compression", {}, {}},
            {"s4-kimachi-traction", s4, "Kimachi sandstone, traction (fig. 11, table 2)", "kimachi-sandstone-micro-traction", {}, {}},
            {"s4-tako-traction", s4, "Tako sandstone, traction (fig. 12, table 3)", "tako-sandstone-micro-traction", {}, {}},
            {"s4-kimachi-shear", s4, "Kimachi sandstone, shear at constant normal stress (eq. 5)", "kimachi-sandstone-micro-shear", {}, {}},
            {"s6-akiyoshi-traction", s6, "Akiyoshi marble, traction (fig. 13, table 4)", "akiyoshi-marble-regular-traction", {}, {}},
            {"s6-akiyoshi-compression", s6, "Akiyoshi marble, compression (fig. 14, table 4)", "akiyoshi-marble-regular-compression", {}, {}},
            {"s6-kimachi-traction", s6, "Kimachi sandstone, traction (fig. 15, table 5)", "kimachi-sandstone-regular-traction", {}, {}},
            {"s6-tako-traction", s6, "Tako sandstone, traction (fig. 16, table 6)", "tako-sandstone-regular-traction", {}, {}},
            {"s6-kimachi-5x10", s6, "Kimachi sandstone, 5 × 10 disks, to the peak", "kimachi-sandstone-regular-traction", sized(5), {}},
            {"s6-kimachi-10x20", s6, "Kimachi sandstone, 10 × 20 disks, to the peak", "kimachi-sandstone-regular-traction", sized(10), {}},
            {"s7-akiyoshi-traction", s7, "Akiyoshi marble, traction (fig. 18, table 7)", "akiyoshi-marble-irregular-traction", {}, two_configurations},
            {"s7-akiyoshi-compression", s7, "Akiyoshi marble, compression (table 7)", "akiyoshi-marble-irregular-compression", {}, two_configurations},
            {"s7-tako-traction", s7, "Tako sandstone, traction (fig. 19, table 8)", "tako-sandstone-irregular-traction", {}, two_configurations},
            {"s7-akiyoshi-traction-signed", s7, "Akiyoshi marble, traction, p = −σ_n", "akiyoshi-marble-irregular-traction", read("signed"), two_configurations},
            {"s7-akiyoshi-compression-signed", s7, "Akiyoshi marble, compression, p = −σ_n", "akiyoshi-marble-irregular-compression", read("signed"),
             two_configurations},
            {"s7-tako-traction-signed", s7, "Tako sandstone, traction, p = −σ_n", "tako-sandstone-irregular-traction", read("signed"), two_configurations},
            {"s7-akiyoshi-traction-paper-sign", s7, "Akiyoshi marble, traction, p = +σ_n", "akiyoshi-marble-irregular-traction", read("paper_sign"),
             two_configurations},
            {"s7-akiyoshi-compression-paper-sign", s7, "Akiyoshi marble, compression, p = +σ_n", "akiyoshi-marble-irregular-compression",
             read("paper_sign"), two_configurations},
            {"s7-tako-traction-paper-sign", s7, "Tako sandstone, traction, p = +σ_n", "tako-sandstone-irregular-traction", read("paper_sign"),
             two_configurations},
        };
    }();
    return experiments;
}

const std::vector<Statement>& paper_statements() {
    static const std::vector<Statement> statements = [] {
        using K = Tolerance::Kind;
        const std::string s3 = paper_sections()[0], s4 = paper_sections()[1], s5 = paper_sections()[2], s6 = paper_sections()[3],
                          s7 = paper_sections()[4];
        std::vector<Statement> v;
        const auto add = [&](Statement s) { v.push_back(std::move(s)); };
        // §3: the ideal material's families (the paper gives no values: the preset's, in compression).
        add({"s3.b2.residual.negative", s3, "The |b2| increments increase the residual strength in compression", "§3, figs. 4–5",
             "residual stress at ε = 2 %, b2 = −1 GPa minus b2 = 0", "MPa", 0.0, {K::at_least, 0.0},
             [](const Evidence& e) { return residual_mpa(family(e, "b2").front()) - residual_mpa(family(e, "b2")[2]); },
             Verdict::differs,
             "H = b1(α + b5)^b4 + b2 α + b3: a negative b2 lowers the yield stress as α grows, so |b2| lowers the residual for "
             "b2 < 0; the paper's next sentence (\"when b2 decreases the material becomes more ductile\") states the opposite ordering, "
             "and figs. 4–5 are missing from our copy",
             reproduction_doc});
        add({"s3.b2.residual.positive", s3, "The |b2| increments increase the residual strength in compression", "§3, figs. 4–5",
             "residual stress at ε = 2 %, b2 = +1 GPa minus b2 = 0", "MPa", 0.0, {K::at_least, 0.0},
             [](const Evidence& e) { return residual_mpa(family(e, "b2").back()) - residual_mpa(family(e, "b2")[2]); }, Verdict::reproduced, "", ""});
        add({"s3.b1.residual", s3, "when b1 increases the material presents … a decrease of residual strength in compression", "§3, figs. 6–7",
             "smallest fall of the residual at ε = 2 % from one b1 = |b3| member to the next (2.5 … 30 MPa)", "MPa", 0.0, {K::at_least, 0.0},
             [](const Evidence& e) { return smallest_rise(family(e, "b1"), [](const MicroRun& r) { return -residual_mpa(r); }); },
             Verdict::reproduced, "", ""});
        add({"s3.b1.brittle", s3, "when b1 increases the material presents an increasing brittleness", "§3, figs. 6–7",
             "smallest rise of the sudden drop (% of peak) from one b1 = |b3| member to the next", "%", 0.0, {K::at_least, 0.0},
             [](const Evidence& e) { return smallest_rise(family(e, "b1"), brittleness_pct); }, Verdict::reproduced, "", ""});
        add({"s3.b4.ductile", s3, "when b4 increases the material presents an increasing ductility and a greater residual strength", "§3, fig. 8",
             "smallest rise of the stress 1 ‰ past the peak from one b4 member to the next, b4 = −9000 … 0", "MPa", 0.0, {K::at_least, 0.0},
             [](const Evidence& e) {
                 std::vector<MicroRun> ascending(family(e, "b4").rbegin(), family(e, "b4").rend());
                 return smallest_rise(ascending, stress_past_peak_mpa);
             },
             Verdict::reproduced, "", ""});
        add({"s3.b4.zero", s3, "when b4 is equal to zero the material becomes elastic perfectly plastic", "§3, fig. 8 (curve b4 = 0)",
             "largest departure from σ_C after the peak, b4 = 0", "% of σ_C", 0.0, {K::at_most, 1e-6},
             [](const Evidence& e) {
                 const MicroRun& r = family(e, "b4").front();
                 const double peak = r.curves.front().metrics.peak_stress;
                 double largest = 0.0;
                 const std::vector<sim::MicroRow>& rows = r.curves.front().rows;
                 for (std::size_t k = r.curves.front().metrics.peak_index; k < rows.size(); ++k)
                     largest = std::max(largest, std::abs(-rows[k].stress - peak));
                 return 100.0 * largest / peak;
             },
             Verdict::reproduced, "", ""});
        add({"s3.b4.brittle", s3, "after the peak stress the strength of the material suddenly drops", "§3, fig. 8 (curve b4 = −9000)",
             "one-step fall after the peak, b4 = −9000", "% of peak", 5.0, {K::at_least, 0.0},
             [](const Evidence& e) { return brittleness_pct(family(e, "b4").back()); }, Verdict::reproduced, "", ""});

        // §4: the micromodel with tables 1–3; the laboratory facts of Okubo & Fukui.
        const auto exact = [&](std::string id, std::string claim, std::string source, std::string quantity, std::string unit, double paper,
                               std::function<double(const Evidence&)> ours, double tolerance = 0.005) {
            add({std::move(id), "", std::move(claim), std::move(source), std::move(quantity), std::move(unit), paper, {K::relative, tolerance},
                 std::move(ours), Verdict::reproduced, "", ""});
        };
        const auto in_section = [&](const std::string& section, std::size_t from) {
            for (std::size_t k = from; k < v.size(); ++k)
                if (v[k].section.empty()) v[k].section = section;
        };
        std::size_t first = v.size();
        exact("s4.akiyoshi.traction.modulus", "E_n = 9.629e9 N/m² (the micromodel's E is E_n)", "table 1, fig. 9", "E", "GPa", 9.629,
              [](const Evidence& e) { return modulus_gpa(e, "s4-akiyoshi-traction"); });
        exact("s4.akiyoshi.traction.peak", "σ_T = 2.6 MPa", "table 1, fig. 9", "peak stress", "MPa", 2.6,
              [](const Evidence& e) { return peak_mpa(e, "s4-akiyoshi-traction"); });
        exact("s4.akiyoshi.compression.peak", "σ_C = 67 MPa", "table 1, fig. 10", "peak stress", "MPa", 67.0,
              [](const Evidence& e) { return peak_mpa(e, "s4-akiyoshi-compression"); });
        exact("s4.akiyoshi.compression.linear", "The plastic function for this material is linear in compression", "§4.1, fig. 10, table 1",
              "post-peak slope, E b2/(E + b2) for b2 = −4.5e9 Pa", "GPa", 9.629 * -4.5 / (9.629 - 4.5),
              [](const Evidence& e) { return curve(e, "s4-akiyoshi-compression").post_peak_slope.value_or(nan) / 1e9; });
        exact("s4.kimachi.modulus", "modulus of elasticity E = 4.9E+9 N/m² (laboratory)", "§6.2, fig. 11, table 2", "E", "GPa", 4.9,
              [](const Evidence& e) { return modulus_gpa(e, "s4-kimachi-traction"); });
        exact("s4.kimachi.peak", "tensile strength σt = 3.5E+6 (laboratory)", "§6.2, fig. 11, table 2", "peak stress", "MPa", 3.5,
              [](const Evidence& e) { return peak_mpa(e, "s4-kimachi-traction"); });
        add({"s4.kimachi.drop", s4, "After the peak load the strength of the material suddenly drops to 20% of the peak value (laboratory)",
             "§6.2, fig. 11", "stress after the sudden drop", "% of peak", 20.0, {K::absolute, 3.0},
             [](const Evidence& e) { return drop_pct(e, "s4-kimachi-traction"); }, Verdict::reproduced, "", ""});
        add({"s4.kimachi.decline", s4, "the loading capacity decreases continuously until it reaches 5% of the peak strength (laboratory)",
             "§6.2, fig. 11", "lowest stress of the continuous decline after the drop", "% of peak", 5.0, {K::at_most, 0.0},
             [](const Evidence& e) { return lowest_after_drop_pct(e.run("s4-kimachi-traction").curve); }, Verdict::reproduced, "", ""});
        exact("s4.tako.modulus", "E = 4.0E+9 N/m² (laboratory)", "§6.3, fig. 12, table 3", "E", "GPa", 4.0,
              [](const Evidence& e) { return modulus_gpa(e, "s4-tako-traction"); });
        exact("s4.tako.peak", "tensile strength σt = 3.0E+6 (laboratory)", "§6.3, fig. 12, table 3", "peak stress", "MPa", 3.0,
              [](const Evidence& e) { return peak_mpa(e, "s4-tako-traction"); });
        add({"s4.tako.drop", s4, "the strength suddenly drops to 23% of the peak value (laboratory)", "§6.3, fig. 12, table 3 (b2 read as −4.695e2 MPa)",
             "stress after the sudden drop", "% of peak", 23.0, {K::absolute, 3.0},
             [](const Evidence& e) { return drop_pct(e, "s4-tako-traction"); }, Verdict::reproduced, "", ""});
        add({"s4.tako.decline", s4, "until it reaches 2% of the peak strength (laboratory)", "§6.3, fig. 12", "lowest stress of the continuous decline after the drop",
             "% of peak", 2.0, {K::at_most, 0.0}, [](const Evidence& e) { return lowest_after_drop_pct(e.run("s4-tako-traction").curve); },
             Verdict::reproduced, "", ""});
        add({"s4.shear.limit", s4, "ñ(σ_n) = η(c + σ_n), c = 1 MPa, η = 0.7", "eq. (5), tables 1–8",
             "largest difference of the shear yield stress from η(c + p), p = 0 … 4 MPa", "% of η(c + p)", 0.0, {K::at_most, 0.5},
             [](const Evidence& e) {
                 double largest = 0.0;
                 for (const ShearCurve& c : e.run("s4-kimachi-shear").summary.shear_curves) {
                     const double limit = 0.7 * (1e6 + c.normal_stress);
                     largest = std::max(largest, 100.0 * std::abs(c.measures.curve.peak_stress - limit) / limit);
                 }
                 return largest;
             },
             Verdict::reproduced, "", ""});
        in_section(s4, first);

        // §5: Configuration O, the scaling law of the modulus, the conversion of table 1 to table 4.
        first = v.size();
        add({"s5.porosity", s5, "Its porosity with a near zero mean stress is around n = 22%", "§5 (Configuration O)", "porosity of the 25 × 50 square packing",
             "%", 22.0, {K::absolute, 1.0}, [](const Evidence& e) { return 100.0 * e.porosity.at("s6-akiyoshi-traction"); },
             Verdict::reproduced, "", ""});
        const auto law = [](const Evidence& e) -> const ExponentialLaw& {
            if (!e.scaling) throw std::runtime_error("reproduce: the scaling study did not run");
            return e.scaling->modulus;
        };
        // A size effect the runs resolve: A at least twice its standard error (else C means nothing).
        const auto resolved = [=](const Evidence& e) { return law(e).size_effect && std::abs(law(e).a) > 2.0 * law(e).a_error; };
        const std::string no_size_effect =
            "our irregular packing (0.05 R, the lattice's bonds kept: the one that gives §7's peaks) is as stiff as the lattice at every "
            "size, so Φ_E has no size effect to fit (A ≈ 0 within its error, C undetermined); the paper's packing and sizes are not given";
        add({"s5.modulus.b", s5, "A = −2.0, B = 0.98, C = 0.260 (scaled modulus, y = A e^(−Cx) + B)", "§5, eq. (13)", "B of Φ_E = E/E_n over L/R",
             "", 0.98, {K::absolute, 0.03}, [=](const Evidence& e) { return law(e).b; }, Verdict::reproduced, "", ""});
        add({"s5.modulus.a", s5, "A = −2.0", "§5, eq. (13)", "A of Φ_E (0 where the runs resolve no size effect)", "", -2.0, {K::relative, 0.5},
             [=](const Evidence& e) { return resolved(e) ? law(e).a : 0.0; }, Verdict::differs, no_size_effect, reproduction_doc});
        add({"s5.modulus.c.radius", s5, "C = 0.260", "§5, eq. (13), x = L/R", "C of Φ_E with x = L/R", "", 0.26, {K::relative, 0.5},
             [=](const Evidence& e) { return resolved(e) ? law(e).c : nan; }, Verdict::differs, no_size_effect, reproduction_doc});
        add({"s5.modulus.c.diameter", s5, "C = 0.260", "§5, eq. (13), x = L/D", "C of Φ_E with x = L/(2R)", "", 0.26, {K::relative, 0.5},
             [=](const Evidence& e) { return resolved(e) ? 2.0 * law(e).c : nan; }, Verdict::differs, no_size_effect, reproduction_doc});
        const auto converted = [](const Evidence& e, const std::string& path) {
            if (!e.micro_law || !e.square_law) throw std::runtime_error("reproduce: the square conversion did not run");
            return law_value(*e.square_law, path) / law_value(*e.micro_law, path);
        };
        exact("s5.conversion.strength", "A comparison with Table 1 shows the influence of the scaling procedure: σ_T 2.6 → 5.2 MPa",
              "tables 1 and 4", "σ_T of the square packing over the micromodel's", "", 2.0,
              [=](const Evidence& e) { return converted(e, "material.tension.strength"); }, 1e-12);
        exact("s5.conversion.b4", "b4 −4000 → −2000", "tables 1 and 4", "b4 of the square packing over the micromodel's", "", 0.5,
              [=](const Evidence& e) { return converted(e, "material.tension.b4"); }, 1e-12);
        add({"s5.conversion.modulus", s5, "E_n 9.629e9 → 9.243e9 N/m²", "tables 1 and 4", "E_n of the square packing", "GPa", 9.243, {K::relative, 0.01},
             [=](const Evidence& e) { return converted(e, "material.normal_modulus") * 9.629; }, Verdict::differs,
             "on the square lattice E = E_n exactly (model.md §6: the contact length is the pitch), so the exact conversion keeps E_n; "
             "the paper's 4 % lower E_n matches its fitted Φ_E(50) = 0.98, which a square lattice does not have",
             reproduction_doc});
        in_section(s5, first);

        // §6: Configuration O with tables 4–6.
        first = v.size();
        exact("s6.akiyoshi.traction.modulus", "discrepancies … more evident in the elastic range of the traction test (E = E_n of table 4)",
              "§6.1, fig. 13, table 4", "E", "GPa", 9.243, [](const Evidence& e) { return modulus_gpa(e, "s6-akiyoshi-traction"); }, 0.01);
        exact("s6.akiyoshi.traction.peak", "σ_T/2 of table 4 (5.2 MPa per contact)", "§6.1, fig. 13, table 4", "peak stress", "MPa", 2.6,
              [](const Evidence& e) { return peak_mpa(e, "s6-akiyoshi-traction"); }, 0.01);
        exact("s6.akiyoshi.compression.peak", "in the compression test the results of the numerical model correspond quite well with the real behaviour",
              "§6.1, fig. 14, table 4", "peak stress (σ_C/2)", "MPa", 67.0, [](const Evidence& e) { return peak_mpa(e, "s6-akiyoshi-compression"); }, 0.01);
        exact("s6.kimachi.modulus", "the model is able to capture the real material behaviour (E = 4.9E+9 N/m²)", "§6.2, fig. 15, table 5", "E", "GPa", 4.9,
              [](const Evidence& e) { return modulus_gpa(e, "s6-kimachi-traction"); }, 0.05);
        exact("s6.kimachi.peak", "the model is able to capture the real material behaviour (σt = 3.5E+6)", "§6.2, fig. 15, table 5", "peak stress", "MPa", 3.5,
              [](const Evidence& e) { return peak_mpa(e, "s6-kimachi-traction"); }, 0.01);
        const std::string plateau =
            "table 5 (6) prints the tension b2 as 0, where table 2 (3) has −469.5 MPa: the packing's law then ends on a plateau at "
            "(σ_T + b3)/2 instead of declining, and its drop lands higher; the paper's curve, fig. 15 (16), is missing from our copy";
        add({"s6.kimachi.drop", s6, "This is specially true for the softening branch (laboratory: suddenly drops to 20%)", "§6.2, fig. 15, table 5",
             "stress after the sudden drop, homogeneous branch", "% of peak", 20.0, {K::absolute, 3.0},
             [](const Evidence& e) {
                 const auto& b = e.run("s6-kimachi-traction").summary.post_peak_branches;
                 return b ? 100.0 * b->branches.at("homogeneous").drop_fraction.value_or(1.0) : nan;
             },
             Verdict::differs, plateau, packing_doc});
        add({"s6.kimachi.decline", s6, "decreases continuously until it reaches 5% of the peak strength (laboratory)", "§6.2, fig. 15, table 5",
             "lowest stress of the continuous decline after the drop, homogeneous branch", "% of peak", 5.0, {K::at_most, 0.0},
             [](const Evidence& e) { return lowest_after_drop_pct(e.run("s6-kimachi-traction").other_branch); }, Verdict::differs, plateau,
             packing_doc});
        exact("s6.tako.modulus", "The comparison … is depicted in Fig. 16 (E = 4.0E+9 N/m²)", "§6.3, fig. 16, table 6", "E", "GPa", 4.0,
              [](const Evidence& e) { return modulus_gpa(e, "s6-tako-traction"); }, 0.05);
        exact("s6.tako.peak", "σt = 3.0E+6 (laboratory)", "§6.3, fig. 16, table 6", "peak stress", "MPa", 3.0,
              [](const Evidence& e) { return peak_mpa(e, "s6-tako-traction"); }, 0.01);
        add({"s6.tako.drop", s6, "suddenly drops to 23% of the peak value (laboratory)", "§6.3, fig. 16, table 6", "stress after the sudden drop, homogeneous branch",
             "% of peak", 23.0, {K::absolute, 3.0},
             [](const Evidence& e) {
                 const auto& b = e.run("s6-tako-traction").summary.post_peak_branches;
                 return b ? 100.0 * b->branches.at("homogeneous").drop_fraction.value_or(1.0) : nan;
             },
             Verdict::differs, plateau, packing_doc});
        add({"s6.micro.macro", s6, "There is, in fact, a good coincidence between the numerical results of the micro- and macromodels", "§6.1, figs. 13–16",
             "largest difference between the homogeneous branch and the micromodel of the packing's law, four presets", "% of peak", 0.0,
             {K::at_most, 1.0},
             [](const Evidence& e) {
                 double largest = 0.0;
                 for (const char* id : {"s6-akiyoshi-traction", "s6-akiyoshi-compression", "s6-kimachi-traction", "s6-tako-traction"}) {
                     const auto& b = e.run(id).summary.post_peak_branches;
                     largest = std::max(largest, b ? b->branches.at("homogeneous").max_difference_to_micromodel_pct : nan);
                 }
                 return largest;
             },
             Verdict::reproduced, "", ""});
        add({"s6.size", s6, "This permits to obtain the same results with different number of disks", "§6.1",
             "largest difference of E and peak between 5 × 10, 10 × 20 and 25 × 50 disks", "%", 0.0, {K::at_most, 0.5},
             [](const Evidence& e) {
                 const double e0 = modulus_gpa(e, "s6-kimachi-traction"), p0 = peak_mpa(e, "s6-kimachi-traction");
                 double largest = 0.0;
                 for (const char* id : {"s6-kimachi-5x10", "s6-kimachi-10x20"})
                     largest = std::max({largest, 100.0 * std::abs(modulus_gpa(e, id) / e0 - 1.0), 100.0 * std::abs(peak_mpa(e, id) / p0 - 1.0)});
                 return largest;
             },
             Verdict::reproduced, "", ""});
        in_section(s6, first);

        // §7: the irregular packing with tables 7–8, every configuration.
        first = v.size();
        const auto mean_peak = [](std::string id) { return [id](const Evidence& e) { return mean(e, id, "peak_stress_pa") / 1e6; }; };
        const auto mean_modulus = [](std::string id) { return [id](const Evidence& e) { return mean(e, id, "young_modulus_pa") / 1e9; }; };
        exact("s7.akiyoshi.traction.peak", "to obtain the same uniaxial strength (in traction and compression)", "§7, fig. 18, table 7",
              "peak stress, mean of the configurations", "MPa", 2.6, mean_peak("s7-akiyoshi-traction"), 0.05);
        exact("s7.akiyoshi.compression.peak", "to obtain the same uniaxial strength (in traction and compression)", "§7, table 7",
              "peak stress, mean of the configurations", "MPa", 67.0, mean_peak("s7-akiyoshi-compression"), 0.05);
        exact("s7.tako.peak", "capture the macrobehaviour of the irregular packing under uniaxial traction", "§7.2, fig. 19, table 8",
              "peak stress, mean of the configurations", "MPa", 3.0, mean_peak("s7-tako-traction"), 0.05);
        const std::string lattice_stiff =
            "with tables 7–8 our irregular packing is exactly as stiff as the lattice (E = E_n = 7.45 / 3.27 GPa); a packing of ours "
            "gets the paper's ≈ 22 % more stiffness only with ≈ 1 extra bond per disk, and then loses 17–20 % of its tensile peak";
        add({"s7.akiyoshi.modulus", s7, "the elastic part corresponds quite well with the behaviour of the micromechanical model", "§7.1, fig. 18, table 7",
             "E, mean of the configurations", "GPa", 9.629, {K::relative, 0.05}, mean_modulus("s7-akiyoshi-traction"), Verdict::differs,
             lattice_stiff, packing_doc});
        add({"s7.tako.modulus", s7, "the elastic part corresponds quite well with the micromechanical model", "§7.2, fig. 19, table 8",
             "E, mean of the configurations", "GPa", 4.0, {K::relative, 0.05}, mean_modulus("s7-tako-traction"), Verdict::differs, lattice_stiff,
             packing_doc});
        add({"s7.stiffness", s7, "it is necessary change the value of the normal and tangential contact stiffness in a range of ≈20 %", "§7, tables 4 and 7",
             "change of E_n from the square packing's that our scaling law gives (1/Φ_E − 1 at the §7 packing's L/R)", "%", -19.4, {K::absolute, 5.0},
             [=](const Evidence& e) { return 100.0 * (1.0 / law(e).at(e.scaling->target_size) - 1.0); }, Verdict::differs, lattice_stiff,
             packing_doc});
        // The paper's regular curve is the homogeneous branch (docs/packing-results.md §5); ours drop to the mean over the configurations.
        const auto more_brittle = [](std::string irregular, std::string regular) {
            return [irregular, regular](const Evidence& e) {
                const auto& b = e.run(regular).summary.post_peak_branches;
                return mean_drop_pct(e, irregular) - (b ? 100.0 * b->branches.at("homogeneous").drop_fraction.value_or(1.0) : nan);
            };
        };
        add({"s7.akiyoshi.brittle", s7, "in the irregular one the influence of the tangential component … produce a more brittle behaviour", "§7.1, figs. 13 and 18",
             "stress after the drop, irregular (mean) minus regular (homogeneous branch)", "% of peak", 0.0, {K::at_most, 0.0},
             more_brittle("s7-akiyoshi-traction", "s6-akiyoshi-traction"), Verdict::reproduced, "", ""});
        add({"s7.tako.brittle", s7, "the irregular array presents a more brittle behaviour", "§7.2, figs. 16 and 19",
             "stress after the drop, irregular (mean) minus regular (homogeneous branch)", "% of peak", 0.0, {K::at_most, 0.0},
             more_brittle("s7-tako-traction", "s6-tako-traction"), Verdict::reproduced, "", ""});
        add({"s7.tako.residual", s7, "The residual tensile stress is almost 20% larger with respect to the real behaviour of the material", "§7.2, fig. 19",
             "stress after the drop (mean) over the laboratory's 23 % of peak", "", 1.2, {K::absolute, 0.1},
             [](const Evidence& e) { return mean_drop_pct(e, "s7-tako-traction") / 23.0; }, Verdict::reproduced, "", ""});
        add({"s7.contacts", s7, "This is due, as previously stated, to the global increment of active contacts", "§7.1",
             "coordination number of the irregular packing minus the lattice's", "", 0.01, {K::at_least, 0.0},
             [](const Evidence& e) {
                 return mean(e, "s7-akiyoshi-traction", "coordination_number") - mean(e, "s6-akiyoshi-traction", "coordination_number");
             },
             Verdict::differs,
             "the presets' packing (0.05 R) bonds exactly the lattice's pairs; a perturbation large enough to bond more pairs "
             "ruins compression (docs/packing-results.md §3)",
             packing_doc});
        in_section(s7, first);
        return v;
    }();
    return statements;
}

std::string statements_markdown() {
    const auto cell = [](std::string text) {
        for (std::size_t k = text.find('|'); k != std::string::npos; k = text.find('|', k + 2)) text.replace(k, 1, "\\|");
        return text;
    };
    std::string md = "| statement | the paper | compared | paper | tolerance | known verdict |\n|---|---|---|---|---|---|\n";
    for (const Statement& s : paper_statements()) {
        const std::string unit = s.unit.empty() ? "" : " " + s.unit;
        md += "| `" + s.id + "` | “" + cell(s.claim) + "” (" + cell(s.source) + ") | " + cell(s.quantity) + " | " + format_number(s.paper, "%.4g") +
              unit + " | " + cell(tolerance_text(s.tolerance, s.unit)) + " | " + verdict_name(s.expected) +
              (s.expected == Verdict::differs ? ": " + cell(s.reason) : "") + " |\n";
    }
    return md;
}

Reproduction reproduce(const ReproduceOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const int threads = options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    const fs::path folder = output_folder(options.out, "reproduce", options.force);
    Evidence evidence;
    const auto say = [&](const std::string& line) {
        if (!options.quiet) std::cerr << "rockdem reproduce: " << line << "\n";
    };
    const auto elapsed = [](std::chrono::steady_clock::time_point since) {
        return format_number(std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count(), "%.1f") + " s";
    };
    std::map<std::string, Scenario> scenarios;
    for (const Experiment& x : reproduction_experiments()) {
        std::vector<Assignment> changes = x.changes;
        if (options.quick) changes.insert(changes.end(), x.quick.begin(), x.quick.end());
        const Scenario scenario = load_scenario(bundled_preset_dir() + "/" + x.preset + ".json", changes);
        const Scenario threaded = scenario.specimen.is_assembly() ? assigned(scenario, {set("solver.threads", threads)}) : scenario;
        const auto run_start = std::chrono::steady_clock::now();
        fs::create_directories(folder / "runs" / x.id);
        evidence.runs.emplace(x.id, run_into(threaded, folder / "runs" / x.id, true));
        say(x.section.substr(0, x.section.find(' ')) + " " + x.title + ": " + elapsed(run_start));
        scenarios.emplace(x.id, threaded);
    }
    const Scenario& sensitivity = scenarios.at("s3-sensitivity");
    for (const Family& f : sensitivity.test.families) {
        std::vector<MicroRun>& members = evidence.families[f.name];
        for (const FamilyMember& m : f.members) members.push_back(run_micro(member_scenario(sensitivity, f, m)));
    }
    evidence.porosity["s6-akiyoshi-traction"] = build_specimen(scenarios.at("s6-akiyoshi-traction"), 0).porosity;

    // §5 on the §7 packing, with table 1's law carried to it (the paper's procedure).
    const Scenario& micro = scenarios.at("s4-akiyoshi-traction");
    const sim::CurveMetrics& micro_metrics = evidence.run("s4-akiyoshi-traction").summary.measures.curve;
    evidence.scaling_micro_modulus = micro_metrics.young_modulus.value_or(0.0);
    evidence.scaling_micro_peak = micro_metrics.peak_stress;
    std::vector<Assignment> packing = {set("solver.threads", threads)};
    if (options.quick) packing.insert(packing.end(), {set("specimen.columns", 10), set("specimen.rows", 20), set("specimen.configurations", 2)});
    const auto scaling_start = std::chrono::steady_clock::now();
    evidence.scaling = run_scaling_study(packing_template(micro, SpecimenKind::irregular, packing), evidence.scaling_micro_modulus,
                                         evidence.scaling_micro_peak);
    say("§5 the scaling study (" + std::to_string(evidence.scaling->runs.size()) + " runs): " + elapsed(scaling_start));
    evidence.micro_law = micro;
    evidence.square_law = converted_preset(packing_template(micro, SpecimenKind::square, {}), 1.0, 0.5, "table 1 on the square packing");

    std::vector<Judgement> judgements;
    for (const Statement& s : paper_statements()) {
        double ours = nan;
        try {
            ours = s.ours(evidence);
        } catch (const std::exception& e) {
            std::cerr << "rockdem reproduce: " << s.id << ": " << e.what() << "\n";
        }
        judgements.push_back(judge(s, ours));
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_reproduction(folder, evidence, judgements, options.quick, wall);
    return {folder, judgements, wall};
}

}  // namespace rockdem::workbench
