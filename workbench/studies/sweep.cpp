#include "workbench/studies/sweep.h"

#include "workbench/output/run_folder.h"

#include "workbench/run/assembly_run.h"
#include "workbench/run/checkpoint.h"
#include "workbench/system/distribute.h"
#include "workbench/output/figures.h"
#include "workbench/run/micro_run.h"
#include "workbench/system/output_files.h"
#include "workbench/preset/preset_reader.h"
#include "workbench/system/progress.h"
#include "render/png.h"
#include "workbench/output/report.h"
#include "workbench/system/formatting.h"
#include "workbench/preset/scenario_reader.h"

#include <algorithm>
#include <iostream>

namespace rockdem::workbench {

namespace fs = std::filesystem;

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
        SweepMember point{label, values, {}, nullptr};
        try {
            point.scenario = load_scenario(preset, member);
        } catch (const PresetError&) {
            point.refusal = std::current_exception();
        }
        members.push_back(std::move(point));
        more = false;
        for (std::size_t a = axes.size(); a-- > 0;) {
            if (++index[a] < axes[a].values.size()) { more = true; break; }
            index[a] = 0;
        }
    }
    if (members.empty()) throw PresetError("rockdem sweep", "", "expected at least one --vary PATH=V1,V2,…");
    if (std::all_of(members.begin(), members.end(), [](const SweepMember& m) { return bool(m.refusal); }))
        std::rethrow_exception(members.front().refusal);
    return members;
}

std::string refusal_reason(const SweepMember& member) {
    if (!member.refusal) return {};
    try {
        std::rethrow_exception(member.refusal);
    } catch (const std::exception& e) {
        return e.what();
    }
}

Task member_task(const Scenario& scenario, const fs::path& folder) {
    sim::ByteWriter out;
    out.put(std::string_view(scenario.file));
    out.put(std::string_view(scenario.document_text()));
    return {&member_task_kind, out.bytes(), folder};
}

std::string run_member_task(const std::string& input, const fs::path& folder) {
    sim::ByteReader in(input);
    std::string file, document;
    in.get(file);
    in.get(document);
    Scenario scenario = parse_scenario(file, document);
    scenario.file = file;
    fs::create_directories(folder);
    const RunOutcome outcome = run_into(scenario, folder, true);
    sim::ByteWriter out;
    out.put(std::string_view(summary_bytes(outcome.summary)));
    out.put(outcome.curve.x);
    out.put(outcome.curve.y);
    return out.bytes();
}

const TaskKind member_task_kind{"member", run_member_task};

std::vector<MemberResult> run_sweep(const Scenario& base, const std::vector<SweepAxis>& axes, const std::vector<SweepMember>& members,
                                    const fs::path& folder, bool quiet, const std::function<void(std::size_t member)>& starting,
                                    const SweepAppendix& appendix) {
    const auto name_of = [](std::size_t m) { return "member_" + std::to_string(m); };
    std::vector<Task> tasks;
    std::vector<std::size_t> member_of;  // by task
    for (std::size_t m = 0; m < members.size(); ++m) {
        if (members[m].refusal) continue;
        tasks.push_back(member_task(members[m].scenario, folder / name_of(m)));
        member_of.push_back(m);
    }
    const bool spread = cluster_ranks() > 1;
    const std::vector<TaskOutcome> outcomes = run_tasks(tasks, [&](std::size_t t, int rank) {
        const std::size_t m = member_of[t];
        if (starting) starting(m);
        if (!quiet) std::cout << "running " << name_of(m) << ": " << members[m].label << (spread ? " (rank " + std::to_string(rank) + ")" : "") << std::endl;
    });
    std::vector<MemberResult> results(members.size());
    std::vector<render::Series> curves(members.size());
    for (std::size_t m = 0; m < members.size(); ++m) results[m].error = refusal_reason(members[m]);
    for (std::size_t t = 0; t < tasks.size(); ++t) {
        const std::size_t m = member_of[t];
        results[m].error = outcomes[t].error;
        if (!outcomes[t].error.empty()) continue;
        sim::ByteReader in(outcomes[t].value);
        std::string summary;
        in.get(summary);
        sim::ByteReader summary_in(summary);
        results[m].summary = summary_from_bytes(summary_in);
        in.get(curves[m].x);
        in.get(curves[m].y);
    }

    std::string combined = "member,strain,stress_pa\n";
    std::string summary = "member,label";
    for (const SweepAxis& axis : axes) summary += "," + axis.path;
    // Columns added at the end: members of several configurations report their scatter there,
    // failed members their reason.
    summary += ",young_modulus_pa,peak_stress_pa,strain_at_peak,post_peak_drop_fraction,configurations,young_modulus_sd_pa,"
               "peak_stress_sd_pa,coordination_number,error\n";
    render::PlotSpec plot;
    plot.title = base.name + ": sweep";
    plot.x_label = "strain (‰)";
    plot.y_label = stress_axis_label(base);
    std::string rows;
    const double sign = loading_sign(base);
    for (std::size_t m = 0; m < members.size(); ++m) {
        const std::string name = name_of(m);
        summary += std::to_string(m) + ",\"" + members[m].label + "\"";
        for (const std::string& v : members[m].values) summary += "," + v;
        const std::string& error = results[m].error;
        const std::string link = fs::exists(folder / name / "report.html") ? "<a href=\"" + name + "/report.html\">" + name + "</a>" : name;
        if (!error.empty()) {
            summary += ",,,,,,,,," + csv_field(error) + "\n";
            rows += "<tr><td>" + link + "</td><td>" + html_escape(members[m].label) + "</td><td colspan=\"4\" class=\"bad\">failed: " +
                    html_escape(error) + "</td></tr>\n";
            continue;
        }
        const RunSummary& r = results[m].summary;
        render::Series& curve = curves[m];
        for (std::size_t k = 0; k < curve.x.size(); ++k)
            combined += std::to_string(m) + "," + format_number(sign * curve.x[k] * 1e-3) + "," + format_number(sign * curve.y[k] * 1e6) + "\n";
        const auto value = [&](const char* key) {
            const std::optional<double> v = r.measures.value(key);
            return v ? format_number(*v) : std::string();
        };
        const auto deviation = [&](const char* key) { return r.statistics.empty() ? std::string("0") : format_number(r.statistics.at(key).deviation); };
        const auto measure = [&](const char* key, const char* none) {
            const std::optional<double> v = r.measures.value(key);
            return v ? format_measure(key, *v) : std::string(none);
        };
        summary += "," + value("young_modulus_pa") + "," + value("peak_stress_pa") + "," + value("strain_at_peak") + "," +
                   value("post_peak_drop_fraction") + "," + std::to_string(std::max<std::size_t>(1, r.configurations.size())) +
                   "," + deviation("young_modulus_pa") + "," + deviation("peak_stress_pa") + "," + value("coordination_number") + ",\n";
        curve.label = members[m].label;
        curve.color = render::series_color(m);
        plot.series.push_back(curve);
        rows += "<tr><td>" + link + "</td><td>" + members[m].label + "</td><td>" +
                measure("young_modulus_pa", "") + "</td><td>" + measure("peak_stress_pa", "") + "</td><td>" + measure("strain_at_peak", "") +
                "</td><td>" + measure("post_peak_drop_fraction", "—") + "</td></tr>\n";
    }
    write_file_atomically(folder / "sweep.csv", combined);
    write_file_atomically(folder / "summary.csv", summary);
    {
        render::Canvas canvas(base.output.frame_width, base.output.frame_height);
        ImDrawList* list = canvas.begin();
        render::draw_plot(list, canvas.fonts(), ImVec2(0, 0), ImVec2(float(canvas.width()), float(canvas.height())), plot);
        write_file_atomically(folder / "family.png", render::encode_png(canvas.finish()));
    }
    const std::string last_section = appendix ? appendix(results) : std::string();
    write_file_atomically(folder / "report.html",
                          html_page_start(base.name + " sweep", base.material.rock + ": sweep of " + base.name) +
                              "<img src=\"family.png\" alt=\"family\">\n<table><tr><th>member</th><th>values</th><th>E</th><th>peak</th><th>strain at peak</th><th>drop to</th></tr>\n" +
                              rows + "</table>\n<p>Data: <a href=\"summary.csv\">summary.csv</a>, <a href=\"sweep.csv\">sweep.csv</a></p>" + last_section + html_page_end);
    return results;
}

}  // namespace rockdem::workbench
