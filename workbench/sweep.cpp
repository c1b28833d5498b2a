#include "sweep.h"

#include "assembly_run.h"
#include "checkpoint.h"
#include "figures.h"
#include "micro_run.h"
#include "output_files.h"
#include "preset_reader.h"
#include "progress.h"
#include "render/png.h"
#include "report.h"
#include "report_common.h"

#include <iostream>

namespace rockdem::workbench {

namespace fs = std::filesystem;

RunOutcome run_into(const Scenario& scenario, const fs::path& folder, bool quiet, const RunControl& control) {
    RunOutcome outcome;
    for (const std::string& warning : scenario.warnings) std::cerr << "rockdem: warning: " << scenario.file << ": " << warning << "\n";
    const double sign = loading_sign(scenario);
    const auto add_point = [&](render::Series& series, double strain, double stress) {
        series.x.push_back(sign * strain * 1e3);
        series.y.push_back(sign * stress / 1e6);
    };
    if (scenario.specimen.is_assembly()) {
        FrameRecorder frames(scenario, folder);
        Progress progress(scenario.name, scenario.test.uniaxial.max_strain, quiet);
        RunObserver observer;
        observer.record = [&](const sim::MacroRow& row, const sim::Assembly& assembly) {
            frames.record(row, assembly);
            progress.update(row.step, row.strain, row.stress, row.broken_tension + row.broken_shear);
        };
        observer.finish = [&](const sim::Assembly& assembly) {
            progress.finish();
            frames.finish(assembly);
        };
        observer.save = [&] { return frames.save(); };
        observer.restore = [&](const std::string& saved) { frames.restore(saved); };
        // A checkpoint is resumed only beside the preset that wrote it.
        if (!control.folder.empty()) write_file_atomically(folder / "preset.json", scenario.document_text() + "\n");
        const AssemblyRun run = run_assembly(scenario, observer, control);
        outcome.interrupted = run.interrupted;
        outcome.summary = write_assembly_outputs(scenario, run, folder);
        if (!run.interrupted && !control.folder.empty()) fs::remove(folder / checkpoint_file_name);
        for (const sim::MacroRow& r : run.configurations.front().result.rows) add_point(outcome.curve, r.strain, r.stress);
        if (!run.other_branch.empty())
            for (const sim::MacroRow& r : run.other_branch.front().result.rows) add_point(outcome.other_branch, r.strain, r.stress);
    } else {
        const MicroRun run = run_micro(scenario);
        outcome.summary = write_micro_outputs(scenario, run, folder);
        for (const sim::MicroRow& r : run.curves.front().rows) add_point(outcome.curve, r.strain, r.stress);
    }
    // The report last: it shows the pictures that are there.
    std::vector<std::string> images;
    for (const char* name : {"curve.png", "post_peak.png", "key_initial.png", "key_peak.png", "key_final.png", "animation.gif"})
        if (fs::exists(folder / name)) images.push_back(name);
    write_file_atomically(folder / "report.html", report_html(scenario, outcome.summary, images));
    return outcome;
}

SweepAxis parse_vary(const std::string& vary) {
    const std::size_t eq = vary.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == vary.size())
        throw PresetError("--vary " + vary, "", "expected PATH=V1,V2,…, e.g. material.tension.b2=-4e8,-2e8,0");
    SweepAxis axis{vary.substr(0, eq), {}};
    const std::string rest = vary.substr(eq + 1);
    for (std::size_t start = 0;;) {
        const std::size_t comma = rest.find(',', start);
        axis.values.push_back(rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return axis;
}

std::vector<SweepMember> sweep_members(const std::string& preset, const std::vector<SweepAxis>& axes,
                                       const std::vector<Assignment>& changes) {
    std::vector<SweepMember> members;
    std::vector<std::size_t> index(axes.size(), 0);
    for (bool more = !axes.empty(); more;) {
        std::vector<Assignment> member = changes;
        std::vector<std::string> values;
        std::string label;
        for (std::size_t a = 0; a < axes.size(); ++a) {
            const std::string& value = axes[a].values[index[a]];
            Assignment at = parse_assignment(axes[a].path + "=" + value, axes[a].origin);
            at.origin = axes[a].origin + " " + axes[a].path + "=…" + value + "…";
            member.push_back(std::move(at));
            values.push_back(value);
            label += (label.empty() ? "" : ", ") + axes[a].path.substr(axes[a].path.rfind('.') + 1) + "=" + value;
        }
        members.push_back({label, values, load_scenario(preset, member)});
        more = false;
        for (std::size_t a = axes.size(); a-- > 0;) {
            if (++index[a] < axes[a].values.size()) { more = true; break; }
            index[a] = 0;
        }
    }
    if (members.empty()) throw PresetError("rockdem sweep", "", "expected at least one --vary PATH=V1,V2,…");
    return members;
}

std::vector<RunSummary> run_sweep(const Scenario& base, const std::vector<SweepAxis>& axes, const std::vector<SweepMember>& members,
                                  const fs::path& folder, bool quiet, const std::function<void(std::size_t member)>& starting) {
    std::vector<RunSummary> results;
    std::string combined = "member,strain,stress_pa\n";
    std::string summary = "member,label";
    for (const SweepAxis& axis : axes) summary += "," + axis.path;
    // Columns added at the end: members of several configurations report their scatter there.
    summary += ",young_modulus_pa,peak_stress_pa,strain_at_peak,post_peak_drop_fraction,configurations,young_modulus_sd_pa,"
               "peak_stress_sd_pa,coordination_number\n";
    render::PlotSpec plot;
    plot.title = base.name + ": sweep";
    plot.x_label = "strain (‰)";
    plot.y_label = base.test.kind == TestKind::compression ? "compressive stress (MPa)" : "stress (MPa)";
    std::string rows;
    for (std::size_t m = 0; m < members.size(); ++m) {
        const std::string name = "member_" + std::to_string(m);
        if (starting) starting(m);
        if (!quiet) std::cout << "running " << name << ": " << members[m].label << std::endl;
        fs::create_directories(folder / name);
        RunOutcome outcome = run_into(members[m].scenario, folder / name, quiet);
        const RunSummary& r = outcome.summary;
        const double sign = loading_sign(base);
        for (std::size_t k = 0; k < outcome.curve.x.size(); ++k)
            combined += std::to_string(m) + "," + format_number(sign * outcome.curve.x[k] * 1e-3) + "," + format_number(sign * outcome.curve.y[k] * 1e6) + "\n";
        const auto value = [&](const char* key) {
            const std::optional<double> v = r.measures.value(key);
            return v ? format_number(*v) : std::string();
        };
        const auto deviation = [&](const char* key) { return r.statistics.empty() ? std::string("0") : format_number(r.statistics.at(key).deviation); };
        const auto measure = [&](const char* key, const char* none) {
            const std::optional<double> v = r.measures.value(key);
            return v ? format_measure(key, *v) : std::string(none);
        };
        summary += std::to_string(m) + ",\"" + members[m].label + "\"";
        for (const std::string& v : members[m].values) summary += "," + v;
        summary += "," + value("young_modulus_pa") + "," + value("peak_stress_pa") + "," + value("strain_at_peak") + "," +
                   value("post_peak_drop_fraction") + "," + std::to_string(std::max<std::size_t>(1, r.configurations.size())) +
                   "," + deviation("young_modulus_pa") + "," + deviation("peak_stress_pa") + "," + value("coordination_number") + "\n";
        outcome.curve.label = members[m].label;
        outcome.curve.color = render::series_color(m);
        plot.series.push_back(outcome.curve);
        rows += "<tr><td><a href=\"" + name + "/report.html\">" + name + "</a></td><td>" + members[m].label + "</td><td>" +
                measure("young_modulus_pa", "") + "</td><td>" + measure("peak_stress_pa", "") + "</td><td>" + measure("strain_at_peak", "") +
                "</td><td>" + measure("post_peak_drop_fraction", "—") + "</td></tr>\n";
        results.push_back(r);
    }
    write_file_atomically(folder / "sweep.csv", combined);
    write_file_atomically(folder / "summary.csv", summary);
    {
        render::Canvas canvas(base.output.frame_width, base.output.frame_height);
        ImDrawList* list = canvas.begin();
        render::draw_plot(list, canvas.fonts(), ImVec2(0, 0), ImVec2(float(canvas.width()), float(canvas.height())), plot);
        write_file_atomically(folder / "family.png", render::encode_png(canvas.finish()));
    }
    write_file_atomically(folder / "report.html",
                          html_page_start(base.name + " sweep", base.material.rock + ": sweep of " + base.name) +
                              "<img src=\"family.png\" alt=\"family\">\n<table><tr><th>member</th><th>values</th><th>E</th><th>peak</th><th>strain at peak</th><th>drop to</th></tr>\n" +
                              rows + "</table>\n<p>Data: <a href=\"summary.csv\">summary.csv</a>, <a href=\"sweep.csv\">sweep.csv</a></p>" + html_page_end);
    return results;
}

}  // namespace rockdem::workbench
