// The reproduction's report.html and reproduction.csv: a section per paper section, each
// figure redrawn with the laboratory facts the paper quotes, and a table of the statements
// with the paper's value, ours, the difference and the verdict. Every link stays in the folder:
// the docs pages the verdicts cite are copied into it.
#include "workbench/studies/reproduce.h"

#include "workbench/preset/preset_files.h"
#include "workbench/output/figures.h"
#include "workbench/system/output_files.h"
#include "workbench/output/report.h"
#include "workbench/system/formatting.h"
#include "workbench/system/version.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace rockdem::workbench {

namespace fs = std::filesystem;

namespace {

std::string number(double v) { return std::isfinite(v) ? format_number(v, "%.4g") : "undetermined"; }

std::string difference_text(const Judgement& j) {
    if (!std::isfinite(j.ours)) return "—";
    const bool relative = j.statement->tolerance.kind == Tolerance::Kind::relative && j.statement->paper != 0.0;
    const std::string sign = j.difference > 0 ? "+" : "";
    return sign + number(j.difference) + (relative ? " %" : j.statement->unit.empty() ? "" : " " + j.statement->unit);
}

// A laboratory (or table) level on a figure, MPa: the peak's, the drop's and the end's in
// their own colours (after the three curves').
render::Level level(double mpa, const std::string& label) {
    static const std::map<std::string, std::size_t> colours = {{"laboratory drop", 4}, {"laboratory end", 5}};
    std::size_t colour = 3;
    for (const auto& [start, c] : colours)
        if (label.rfind(start, 0) == 0) colour = c;
    return {mpa, label, render::series_color(colour)};
}

struct Figure {
    std::string file, caption;
};

// The paper's figure redrawn: our curves (‰, MPa) and the levels it is judged by.
Figure redraw(const fs::path& folder, const std::string& file, const std::string& title, const std::vector<render::Series>& curves,
              const std::vector<render::Level>& levels, const std::string& caption) {
    render::PlotSpec plot{title, "axial strain (‰)", "stress (MPa), loading sense", true, false, {}, {}, levels};
    for (std::size_t k = 0; k < curves.size(); ++k)
        if (!curves[k].x.empty()) plot.series.push_back(curves[k]);
    write_plots(folder / "figures" / file, {plot}, 900, 560);
    return {"figures/" + file, caption};
}

render::Series styled(render::Series s, const std::string& label, std::size_t colour, bool dashed = false) {
    s.label = label;
    s.color = render::series_color(colour);
    s.dashed = dashed;
    s.thickness = dashed ? 1.5f : 2.0f;
    return s;
}

std::vector<Figure> section_figures(const fs::path& folder, const std::string& section, const Evidence& e) {
    const std::vector<std::string>& sections = paper_sections();
    const auto curve = [&](const std::string& id) { return e.run(id).curve; };
    std::vector<Figure> figures;
    if (section == sections[0]) {
        for (const char* name : {"b2", "b1", "b4"}) {
            figures.push_back({std::string("runs/s3-sensitivity/surface_") + name + ".png", std::string("H(α, ") + name + "): figs. 4 and 6"});
            figures.push_back({std::string("runs/s3-sensitivity/family_") + name + ".png", std::string("the ") + name + " family: figs. 5, 7, 8"});
        }
    } else if (section == sections[1]) {
        figures.push_back(redraw(folder, "fig09.png", "fig. 9: Akiyoshi marble, micromodel, traction (table 1)",
                                 {styled(curve("s4-akiyoshi-traction"), "micromodel, table 1", 0)}, {level(2.6, "σ_T = 2.6 MPa (table 1)")},
                                 "fig. 9 redrawn: the paper quotes no laboratory values for Akiyoshi marble; table 1's strength drawn"));
        figures.push_back(redraw(folder, "fig10.png", "fig. 10: Akiyoshi marble, micromodel, compression (table 1)",
                                 {styled(curve("s4-akiyoshi-compression"), "micromodel, table 1", 0)}, {level(67.0, "σ_C = 67 MPa (table 1)")},
                                 "fig. 10 redrawn: linear softening in compression"));
        figures.push_back(redraw(folder, "fig11.png", "fig. 11: Kimachi sandstone, micromodel, traction (table 2)",
                                 {styled(curve("s4-kimachi-traction"), "micromodel, table 2", 0)},
                                 {level(3.5, "laboratory σt = 3.5 MPa"), level(0.7, "laboratory drop: 20 %"), level(0.175, "laboratory end: 5 %")},
                                 "fig. 11 redrawn with the laboratory facts of Okubo & Fukui that §6.2 quotes"));
        figures.push_back(redraw(folder, "fig12.png", "fig. 12: Tako sandstone, micromodel, traction (table 3)",
                                 {styled(curve("s4-tako-traction"), "micromodel, table 3", 0)},
                                 {level(3.0, "laboratory σt = 3.0 MPa"), level(0.69, "laboratory drop: 23 %"), level(0.06, "laboratory end: 2 %")},
                                 "fig. 12 redrawn with the laboratory facts that §6.3 quotes"));
        figures.push_back({"runs/s4-kimachi-shear/curve.png", "the shear test at p = 0 … 4 MPa: yield at η(c + p)"});
    } else if (section == sections[2]) {
        if (e.scaling) {
            write_scaling_plot(folder / "figures" / "scaling.png", *e.scaling, 1600, 560);
            figures.push_back({"figures/scaling.png", "Φ_E and Φ_t over L/R on the §7 packing with table 1's law, and the paper's law "
                                                      "under both readings of x"});
        }
    } else if (section == sections[3]) {
        const auto regular = [&](const std::string& file, const std::string& title, const std::string& id, const std::string& micro,
                                 const std::string& table, std::vector<render::Level> levels) {
            figures.push_back(redraw(folder, file, title,
                                     {styled(curve(id), "1250 disks, localized (explicit)", 0), styled(e.run(id).other_branch, "1250 disks, homogeneous (implicit)", 1),
                                      styled(curve(micro), "micromodel, " + table, 2, true)},
                                     levels, title + " redrawn: both post-peak branches, the micromodel and the laboratory facts"));
        };
        regular("fig13.png", "fig. 13: Akiyoshi marble, regular packing, traction (table 4)", "s6-akiyoshi-traction", "s4-akiyoshi-traction", "table 1",
                {level(2.6, "σ_T/2 = 2.6 MPa")});
        regular("fig14.png", "fig. 14: Akiyoshi marble, regular packing, compression (table 4)", "s6-akiyoshi-compression", "s4-akiyoshi-compression",
                "table 1", {level(67.0, "σ_C/2 = 67 MPa")});
        regular("fig15.png", "fig. 15: Kimachi sandstone, regular packing, traction (table 5)", "s6-kimachi-traction", "s4-kimachi-traction", "table 2",
                {level(3.5, "laboratory σt = 3.5 MPa"), level(0.7, "laboratory drop: 20 %"), level(0.175, "laboratory end: 5 %")});
        regular("fig16.png", "fig. 16: Tako sandstone, regular packing, traction (table 6)", "s6-tako-traction", "s4-tako-traction", "table 3",
                {level(3.0, "laboratory σt = 3.0 MPa"), level(0.69, "laboratory drop: 23 %"), level(0.06, "laboratory end: 2 %")});
    } else if (section == sections[4]) {
        figures.push_back({"runs/s7-akiyoshi-traction/key_initial.png", "fig. 17: the irregular packing (configuration 1 of the five)"});
        const auto irregular = [&](const std::string& file, const std::string& title, const std::string& id, const std::string& micro,
                                   const std::string& table, std::vector<render::Level> levels) {
            figures.push_back(redraw(folder, file, title,
                                     {styled(curve(id), "irregular packing, configuration 1", 0), styled(curve(micro), "micromodel, " + table, 2, true)},
                                     levels, title + " redrawn; every configuration's curve is in its run's report"));
        };
        irregular("fig18.png", "fig. 18: Akiyoshi marble, irregular packing, traction (table 7)", "s7-akiyoshi-traction", "s4-akiyoshi-traction",
                  "table 1", {level(2.6, "σ_T of table 1: 2.6 MPa")});
        irregular("fig19.png", "fig. 19: Tako sandstone, irregular packing, traction (table 8)", "s7-tako-traction", "s4-tako-traction", "table 3",
                  {level(3.0, "laboratory σt = 3.0 MPa"), level(0.69, "laboratory drop: 23 %")});
    }
    return figures;
}

// The docs pages the verdicts cite, and the figures they show, copied beside the report.
void copy_docs(const fs::path& folder) {
    const fs::path docs = fs::path(bundled_preset_dir()).parent_path() / "docs";
    fs::create_directories(folder / "docs" / "figures");
    for (const char* page : {"reproduction.md", "packing-results.md", "model.md"})
        fs::copy_file(docs / page, folder / "docs" / page, fs::copy_options::overwrite_existing);
    for (const fs::directory_entry& f : fs::directory_iterator(docs / "figures"))
        fs::copy_file(f.path(), folder / "docs" / "figures" / f.path().filename(), fs::copy_options::overwrite_existing);
}

// §7's five configurations (mean ± sd and range) under our reading of the shear limit's pressure
// and the two literal ones, against the laboratory.
std::string scatter_table(const Evidence& e) {
    struct Case {
        const char* label;
        const char* id;
        double laboratory_peak;  // MPa
    };
    const Case cases[] = {{"Akiyoshi marble, traction (table 7)", "s7-akiyoshi-traction", 2.6},
                          {"Akiyoshi marble, compression (table 7)", "s7-akiyoshi-compression", 67.0},
                          {"Tako sandstone, traction (table 8)", "s7-tako-traction", 3.0}};
    const std::pair<const char*, const char*> readings[] = {
        {"", "p = max(0, −σ_n), ours (compression_only)"}, {"-signed", "p = −σ_n (signed)"}, {"-paper-sign", "p = +σ_n (paper_sign)"}};
    std::ostringstream t;
    t << "<p>The scatter of the configurations, and the shear limit ñ = η(c + p) read literally (σ_n positive in compression or in "
         "tension; <a href=\"docs/packing-results.md\">docs/packing-results.md</a> §1):</p>\n<table><tr><th>case</th><th>reading</th>"
         "<th>configurations</th><th>peak, mean ± sd (range)</th><th>against the laboratory</th><th>E, mean ± sd</th></tr>\n";
    for (const Case& c : cases)
        for (const auto& [suffix, reading] : readings) {
            const RunSummary& s = e.run(std::string(c.id) + suffix).summary;
            const Statistics peak = s.statistics.at("peak_stress_pa"), modulus = s.statistics.at("young_modulus_pa");
            t << "<tr><td>" << c.label << "</td><td>" << reading << "</td><td>" << peak.count << "</td><td>" << number(peak.mean / 1e6) << " ± "
              << number(peak.deviation / 1e6) << " MPa (" << number(peak.min / 1e6) << "–" << number(peak.max / 1e6) << ")</td><td>"
              << format_number(100.0 * (peak.mean / 1e6 / c.laboratory_peak - 1.0), "%+.1f") << " %</td><td>" << number(modulus.mean / 1e9) << " ± "
              << number(modulus.deviation / 1e9) << " GPa</td></tr>\n";
        }
    return t.str() + "</table>\n";
}

}  // namespace

void write_reproduction(const fs::path& folder, const Evidence& evidence, const std::vector<Judgement>& judgements, bool quick, double wall_time_s) {
    fs::create_directories(folder / "figures");
    copy_docs(folder);
    std::string csv = "id,section,source,quantity,unit,paper,ours,difference,tolerance,verdict,expected,claim,reason\n";
    for (const Judgement& j : judgements) {
        const Statement& s = *j.statement;
        csv += csv_field(s.id) + "," + csv_field(s.section) + "," + csv_field(s.source) + "," + csv_field(s.quantity) + "," + csv_field(s.unit) + "," +
               number(s.paper) + "," + number(j.ours) + "," + csv_field(difference_text(j)) + "," + csv_field(tolerance_text(s.tolerance, s.unit)) + "," +
               verdict_name(j.verdict) + "," + verdict_name(s.expected) + "," + csv_field(s.claim) + "," +
               csv_field(j.verdict == Verdict::differs ? s.reason : "") + "\n";
    }
    write_file_atomically(folder / "reproduction.csv", csv);

    std::size_t reproduced = 0, unexpected = 0;
    for (const Judgement& j : judgements) {
        reproduced += j.verdict == Verdict::reproduced;
        unexpected += !j.as_expected();
    }
    std::ostringstream html;
    html << html_page_start("rockdem reproduce", "The paper, reproduced: Nardin, Schrefler et al., “Numerical simulation of rock behaviour "
                                                 "through a discrete model”");
    html << "<p class=\"" << (unexpected ? "bad" : "ok") << "\"><b>" << reproduced << " of " << judgements.size()
         << " checkable statements of the paper reproduced</b>; " << judgements.size() - reproduced << " differ, each with its reason below"
         << (unexpected ? "; <b>" + std::to_string(unexpected) + " gave another verdict than this version's known one</b>" : "") << ".</p>\n";
    html << "<p>Every experiment of the paper rerun with its tables as printed (readings of garbled values: <a href=\"docs/model.md\">docs/model.md</a>"
         << "; the statements and their tolerances: <a href=\"docs/reproduction.md\">docs/reproduction.md</a>). A statement is the paper's own words, "
            "a laboratory fact it says its simulations match, or a value its tables imply through the law; the tolerance is stated per row. "
         << (quick ? "<b>Quick reproduction</b> (<code>--quick</code>): two configurations of each irregular packing and a 10 × 20 scaling study; "
                     "the full one runs five configurations and the 25 × 50 study. "
                   : "")
         << "Wall time " << format_number(wall_time_s, "%.0f") << " s; rockdem " << ROCKDEM_VERSION << " (" << ROCKDEM_GIT_COMMIT
         << "). Every number of the tables is in <a href=\"reproduction.csv\">reproduction.csv</a>.</p>\n";
    // Per section, then what differs: statements that share a reason in one line.
    html << "<table><tr><th>section</th><th>reproduced</th><th>differ</th></tr>\n";
    for (const std::string& section : paper_sections()) {
        std::size_t in_section = 0, ok = 0;
        for (const Judgement& j : judgements)
            if (j.statement->section == section) {
                ++in_section;
                ok += j.verdict == Verdict::reproduced;
            }
        html << "<tr><td>" << html_escape(section) << "</td><td>" << ok << "</td><td>" << in_section - ok << "</td></tr>\n";
    }
    html << "</table>\n<h2>What differs</h2>\n<ul>\n";
    std::vector<std::string> reasons;
    for (const Judgement& j : judgements)
        if (j.verdict == Verdict::differs && std::find(reasons.begin(), reasons.end(), j.statement->reason) == reasons.end())
            reasons.push_back(j.statement->reason);
    for (const std::string& reason : reasons) {
        html << "<li>";
        bool first = true;
        for (const Judgement& j : judgements)
            if (j.verdict == Verdict::differs && j.statement->reason == reason) {
                html << (first ? "" : ", ") << "<a href=\"#" << j.statement->id << "\"><code>" << j.statement->id << "</code></a>";
                first = false;
            }
        html << ": " << html_escape(reason.empty() ? "no reason recorded: this statement was reproduced before" : reason) << "</li>\n";
    }
    html << "</ul>\n";

    for (const std::string& section : paper_sections()) {
        html << "<h2>" << html_escape(section) << "</h2>\n<p>Runs: ";
        bool first = true;
        for (const Experiment& x : reproduction_experiments())
            if (x.section == section) {
                html << (first ? "" : "; ") << "<a href=\"runs/" << x.id << "/report.html\">" << html_escape(x.title) << "</a>";
                first = false;
            }
        if (section == paper_sections()[2] && evidence.scaling) {
            html << (first ? "" : "; ") << "the scaling study: " << evidence.scaling->runs.size() << " runs of table 1's law on the §7 packing at L/R = ";
            std::vector<double> sizes;
            for (const ScalingRun& r : evidence.scaling->runs)
                if (std::find(sizes.begin(), sizes.end(), r.size) == sizes.end()) sizes.push_back(r.size);
            for (std::size_t k = 0; k < sizes.size(); ++k) html << (k ? ", " : "") << number(sizes[k]);
            html << " and E_t/E_n = ";
            for (std::size_t k = 0; k < evidence.scaling->ratios.size(); ++k) html << (k ? ", " : "") << number(evidence.scaling->ratios[k]);
            html << " (fit: A = " << number(evidence.scaling->modulus.a) << ", B = " << number(evidence.scaling->modulus.b) << ", C = "
                 << (evidence.scaling->modulus.size_effect ? number(evidence.scaling->modulus.c) : std::string("undetermined")) << " with x = L/R)";
        }
        html << ".</p>\n";
        for (const Figure& f : section_figures(folder, section, evidence))
            html << "<figure style=\"display:inline-block;vertical-align:top;width:46%;margin:0.5em\"><img src=\"" << f.file << "\" alt=\"" << html_escape(f.caption) << "\"><figcaption>" << html_escape(f.caption)
                 << "</figcaption></figure>\n";
        if (section == paper_sections()[4]) html << scatter_table(evidence);
        html << "<table><tr><th>statement</th><th>the paper</th><th>quantity</th><th>paper</th><th>ours</th><th>difference</th><th>tolerance</th>"
                "<th>verdict</th></tr>\n";
        for (const Judgement& j : judgements) {
            const Statement& s = *j.statement;
            if (s.section != section) continue;
            const std::string unit = s.unit.empty() ? "" : " " + s.unit;
            html << "<tr id=\"" << s.id << "\"><td><code>" << s.id << "</code></td><td>“" << html_escape(s.claim) << "” (" << html_escape(s.source)
                 << ")</td><td>" << html_escape(s.quantity) << "</td><td>" << number(s.paper) << html_escape(unit) << "</td><td>" << number(j.ours)
                 << html_escape(unit) << "</td><td>" << html_escape(difference_text(j)) << "</td><td>" << html_escape(tolerance_text(s.tolerance, s.unit))
                 << "</td><td class=\"" << (j.verdict == Verdict::reproduced ? "ok" : "bad") << "\">" << verdict_name(j.verdict);
            if (j.verdict == Verdict::differs && !s.reason.empty())
                html << ": " << html_escape(s.reason) << (s.doc.empty() ? "" : " (<a href=\"" + s.doc + "\">" + s.doc + "</a>)");
            if (!j.as_expected()) html << " <b>(known verdict: " << verdict_name(s.expected) << ")</b>";
            html << "</td></tr>\n";
        }
        html << "</table>\n";
    }
    html << html_page_end;
    write_file_atomically(folder / "report.html", html.str());
}

}  // namespace rockdem::workbench
