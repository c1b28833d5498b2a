#include "workbench/output/excavation_outputs.h"

#include "workbench/output/figures.h"
#include "workbench/output/report.h"
#include "workbench/system/formatting.h"
#include "workbench/system/output_files.h"
#include "render/packing_view.h"
#include "render/png.h"
#include "sim/model/assembly_fields.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <tuple>

namespace rockdem::workbench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The preset's sign (compression positive) for stresses shown to the user.
json compression_positive(const sim::StressTensor& s) { return {{"xx", -s.xx + 0.0}, {"yy", -s.yy + 0.0}, {"xy", -s.xy + 0.0}}; }

double percent_off(double measured, double expected) { return (measured - expected) / std::abs(expected) * 100.0; }

std::string mpa(double pa) { return format_number(pa / 1e6, "%.4g MPa"); }

// A CSV line, printf-formatted.
std::string csv_line(const char* format, ...) {
    char buffer[512];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    return buffer;
}

}  // namespace

ExcavationPictures::ExcavationPictures(const Scenario& scenario, const fs::path& folder)
    : scenario_(scenario), folder_(folder), canvas_(std::make_unique<render::Canvas>(scenario.output.frame_width, scenario.output.frame_height)) {}

ExcavationPictures::~ExcavationPictures() = default;

void ExcavationPictures::draw(const sim::Assembly& assembly, const std::string& name) {
    ImDrawList* list = canvas_->begin();
    render::PackingStyle style;
    render::parse_field(scenario_.output.field, style.field);
    style.magnification = scenario_.output.magnification;
    style.title = scenario_.name + "  ·  " + (name == "installed" ? "under the in-situ stress" : "after the excavation") + "  ·  " +
                  std::to_string(assembly.size()) + " disks";
    render::draw_packing(*canvas_, list, ImVec2(0, 0), ImVec2(float(canvas_->width()), float(canvas_->height())), sim::ShownPacking(assembly), style);
    write_file_atomically(folder_ / ("key_" + name + ".png"), render::encode_png(canvas_->finish()));
}

std::string excavation_result_json(const Scenario& scenario, const ExcavationRun& run) {
    const sim::ExcavationResult& r = run.result;
    const sim::StressTensor& in_situ = scenario.test.excavation.in_situ;
    const sim::StressSamples& m = run.installed;
    const double scale = std::max({std::abs(in_situ.xx), std::abs(in_situ.yy), std::abs(in_situ.xy)});
    json stages = json::array();
    for (const sim::ExcavationStage& s : r.stages)
        stages.push_back({{"phase", s.excavation ? "excavation" : "installation"}, {"stage", s.stage}, {"load", s.load}, {"steps", s.steps},
                          {"unbalanced_force_ratio", s.unbalanced_ratio}, {"settled", s.settled}, {"wall_time_s", s.seconds},
                          {"yielded", s.yielded}, {"broken_tension", s.broken_tension}, {"broken_shear", s.broken_shear}});
    json groups = json::object();
    for (const auto& [name, count] : run.groups) groups[name] = count;
    json result = {
        {"preset", scenario.name},
        {"rock", scenario.material.rock},
        {"test", "excavation"},
        {"specimen", kind_name(scenario.specimen.kind)},
        {"solver", kind_name(scenario.solver.kind)},
        {"disks", run.disks_built},
        {"contacts", run.contacts_built},
        {"porosity", run.porosity},
        {"outline_disks", run.outline_disks},
        {"groups", groups},
        {"removed_disks", r.removed},
        {"steps", r.steps},
        {"stopped_because", r.stopped_because},
        {"wall_time_s", run.seconds},
        {"stages", stages},
        {"installed_stress",
         {{"specified_pa", compression_positive(in_situ)},
          {"mean_pa", compression_positive(m.mean)},
          {"spread_pa", {{"xx", m.spread.xx}, {"yy", m.spread.yy}, {"xy", m.spread.xy}}},
          {"samples", m.samples},
          {"sample_radius_m", run.sample_radius},
          // Each component's error as a fraction of the largest specified component.
          {"error_pct",
           {{"xx", (m.mean.xx - in_situ.xx) / scale * 100.0}, {"yy", (m.mean.yy - in_situ.yy) / scale * 100.0}, {"xy", (m.mean.xy - in_situ.xy) / scale * 100.0}}}}},
        {"damage",
         {{"broken_tension", run.damage.broken_tension}, {"broken_shear", run.damage.broken_shear}, {"depth_m", run.damage.depth},
          {"notch_angle_deg", run.damage.notch_angle_deg}, {"notch_concentration", run.damage.notch_concentration}}},
    };
    if (r.non_finite_disk >= 0) result["non_finite_disk"] = r.non_finite_disk;
    if (const std::optional<KirschComparison>& k = run.kirsch) {
        result["kirsch"] = {{"radius_m", k->radius},
                            {"wall_radius_m", k->wall_radius},
                            {"rings_width_m", k->band},
                            {"wall_contacts", k->wall_contacts},
                            {"wall_hoop_pa", -k->wall_hoop},
                            {"kirsch_rings_hoop_pa", -k->band_kirsch},
                            {"kirsch_wall_hoop_pa", -k->wall_kirsch},
                            {"error_vs_wall_pct", percent_off(k->wall_hoop, k->wall_kirsch)},
                            {"error_vs_rings_pct", percent_off(k->wall_hoop, k->band_kirsch)},
                            {"profile_points", k->profile.size()},
                            {"profile_max_error_beyond_two_radii_pct", k->profile_error_beyond_two_radii * 100.0}};
    }
    return result.dump(2) + "\n";
}

void write_excavation_outputs(const Scenario& scenario, const ExcavationRun& run, const fs::path& folder) {
    write_file_atomically(folder / "result.json", excavation_result_json(scenario, run));
    std::string stages = "phase,stage,load,steps,unbalanced_force_ratio,settled,wall_time_s,yielded,broken_tension,broken_shear\n";
    for (const sim::ExcavationStage& s : run.result.stages)
        stages += csv_line("%s,%d,%.6g,%lld,%.6g,%d,%.4g,%lld,%lld,%lld\n", s.excavation ? "excavation" : "installation", s.stage, s.load,
                                static_cast<long long>(s.steps), s.unbalanced_ratio, int(s.settled), s.seconds, static_cast<long long>(s.yielded),
                                static_cast<long long>(s.broken_tension), static_cast<long long>(s.broken_shear));
    write_file_atomically(folder / "stages.csv", stages);
    std::vector<std::string> images = {"key_installed.png", "key_final.png"};
    if (const std::optional<KirschComparison>& k = run.kirsch) {
        // Compression positive, as the preset states the in-situ stress.
        std::string csv = "angle_deg,radius_m,r_over_a,contacts,sigma_rr_pa,sigma_tt_pa,sigma_rt_pa,kirsch_rr_pa,kirsch_tt_pa,kirsch_rt_pa,error\n";
        std::vector<render::PlotSpec> panels;
        std::map<double, std::size_t> panel_of;
        for (const ProfilePoint& p : k->profile) {
            csv += csv_line("%.6g,%.6g,%.6g,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g\n", p.angle_deg, p.radius, p.radius / k->wall_radius, p.contacts,
                                 -p.measured.rr + 0.0, -p.measured.tt + 0.0, -p.measured.rt + 0.0, -p.kirsch.rr + 0.0, -p.kirsch.tt + 0.0,
                                 -p.kirsch.rt + 0.0, p.error);
            if (!panel_of.count(p.angle_deg)) {
                panel_of[p.angle_deg] = panels.size();
                render::PlotSpec plot;
                plot.title = "radial line at " + format_number(p.angle_deg, "%.3g") + "°";
                plot.x_label = "r / a";
                plot.y_label = "stress, compression positive (MPa)";
                plot.x_from_zero = false;
                for (std::size_t c = 0; c < 4; ++c)
                    plot.series.push_back(series_of(c == 0 ? "σθθ rockdem" : c == 1 ? "σθθ Kirsch" : c == 2 ? "σrr rockdem" : "σrr Kirsch", {}, {},
                                                    c / 2, 2.0f, c % 2 == 1));
                for (std::size_t c : {0, 2}) plot.series[c].points = true;
                panels.push_back(plot);
            }
            render::PlotSpec& plot = panels[panel_of[p.angle_deg]];
            const double x = p.radius / k->wall_radius;
            const double values[4] = {-p.measured.tt, -p.kirsch.tt, -p.measured.rr, -p.kirsch.rr};
            for (std::size_t c = 0; c < 4; ++c) {
                plot.series[c].x.push_back(x);
                plot.series[c].y.push_back(values[c] / 1e6);
            }
        }
        write_file_atomically(folder / "profile.csv", csv);
        write_plots(folder / "profile.png", panels, scenario.output.frame_width, scenario.output.frame_height / 2);
        images.push_back("profile.png");
    }
    // The report: what was asked, what was measured, the pictures.
    const sim::StressTensor& in_situ = scenario.test.excavation.in_situ;
    const sim::StressSamples& m = run.installed;
    std::string html = html_page_start(scenario.name, scenario.material.rock + ": excavation (" + kind_name(scenario.specimen.kind) + ")");
    html += "<p>" + html_escape(scenario.description) + "</p>\n";
    html += "<p>" + std::to_string(run.disks_built) + " disks, " + std::to_string(run.contacts_built) + " contacts, " +
            std::to_string(run.result.removed) + " excavated, " + std::to_string(run.result.steps) + " steps (" + kind_name(scenario.solver.kind) +
            " solver), " + format_number(run.seconds, "%.3g") + " s; " + html_escape(run.result.stopped_because) + ".</p>\n";
    html += "<h2>The in-situ stress (compression positive)</h2>\n<table>\n<tr><th></th><th>specified</th><th>measured mean</th><th>spread</th></tr>\n";
    for (const auto& [name, want, got, spread] : {std::tuple{"σxx", in_situ.xx, m.mean.xx, m.spread.xx}, std::tuple{"σyy", in_situ.yy, m.mean.yy, m.spread.yy},
                                                  std::tuple{"σxy", in_situ.xy, m.mean.xy, m.spread.xy}})
        html += std::string("<tr><td>") + name + "</td><td>" + mpa(-want) + "</td><td>" + mpa(-got) + "</td><td>" + mpa(spread) + "</td></tr>\n";
    html += "</table>\n<p>Mean and standard deviation over " + std::to_string(m.samples) + " circles of " + format_number(run.sample_radius * 1e3, "%.3g") +
            " mm inside the region.</p>\n";
    if (const std::optional<KirschComparison>& k = run.kirsch) {
        html += "<h2>The opening against Kirsch's solution</h2>\n<table>\n";
        html += "<tr><td>hoop stress at the wall across σ1, the first two rings (" + std::to_string(k->wall_contacts) + " contacts)</td><td>" +
                mpa(-k->wall_hoop) + "</td></tr>\n";
        html += "<tr><td>Kirsch over the same rings</td><td>" + mpa(-k->band_kirsch) + "</td></tr>\n";
        html += "<tr><td>Kirsch at the wall, 3σ1 − σ3</td><td>" + mpa(-k->wall_kirsch) + "</td></tr>\n";
        html += "<tr><td>the largest error of the radial profile beyond two radii</td><td>" +
                format_number(k->profile_error_beyond_two_radii * 100.0, "%.3g") + " %</td></tr>\n</table>\n";
    }
    html += "<h2>Damage</h2>\n<p>" + std::to_string(run.damage.broken_tension) + " contacts broken in tension, " +
            std::to_string(run.damage.broken_shear) + " in shear.</p>\n";
    for (const std::string& image : images) html += "<p><img src=\"" + image + "\" style=\"max-width:100%\"></p>\n";
    html += html_page_end;
    write_file_atomically(folder / "report.html", html);
}

}  // namespace rockdem::workbench
