#include "workbench/studies/envelope.h"

#include "workbench/output/figures.h"
#include "workbench/system/output_files.h"
#include "workbench/output/report.h"
#include "workbench/system/formatting.h"
#include "workbench/run/run_summary.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rockdem::workbench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Line {
    double intercept = 0.0, slope = 0.0;
};

Line least_squares_line(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = double(x.size());
    double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        sx += x[k];
        sy += y[k];
        sxx += x[k] * x[k];
        sxy += x[k] * y[k];
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    return {(sy - slope * sx) / n, slope};
}

template <class Fit>
double rms_of(const Fit& fit, const std::vector<EnvelopePoint>& points) {
    double sum = 0.0;
    for (const EnvelopePoint& p : points) sum += std::pow(fit.sigma1(p.confining) - p.peak_axial, 2);
    return std::sqrt(sum / double(points.size()));
}

std::string mpa(double pa) { return format_number(pa / 1e6, "%.4g"); }

// σ1 against σ3 with both fits, and the Mohr circles of the peaks with the Mohr–Coulomb line.
void write_envelope_plot(const Scenario& base, const Envelope& e, const fs::path& file) {
    const double top = std::max_element(e.points.begin(), e.points.end(), [](auto& a, auto& b) { return a.confining < b.confining; })->confining;
    std::vector<double> sigma3, mohr_coulomb_line, hoek_brown_line, measured3, measured1;
    for (int k = 0; k <= 50; ++k) {
        const double s3 = 1.1 * top * k / 50.0;
        sigma3.push_back(s3 / 1e6);
        mohr_coulomb_line.push_back(e.mohr_coulomb.sigma1(s3) / 1e6);
        if (e.hoek_brown) hoek_brown_line.push_back(e.hoek_brown->sigma1(s3) / 1e6);
    }
    std::vector<double> unpeaked3, unpeaked1;
    for (const EnvelopePoint& p : e.points) {
        (p.peaked ? measured3 : unpeaked3).push_back(p.confining / 1e6);
        (p.peaked ? measured1 : unpeaked1).push_back(p.peak_axial / 1e6);
    }
    render::PlotSpec principal;
    principal.title = base.name + ": peak strength";
    principal.x_label = "confining stress σ3 (MPa)";
    principal.y_label = "peak axial stress σ1 (MPa)";
    render::Series runs = series_of("runs", measured3, measured1, 3);
    runs.points = true;
    principal.series.push_back(runs);
    if (!unpeaked3.empty()) {
        render::Series bounds = series_of("no peak by max_strain (lower bounds, not fitted)", unpeaked3, unpeaked1, 7);
        bounds.points = true;
        principal.series.push_back(bounds);
    }
    principal.series.push_back(series_of("Mohr–Coulomb: c " + mpa(e.mohr_coulomb.cohesion) + " MPa, φ " +
                                             format_number(e.mohr_coulomb.friction_angle_deg, "%.3g") + "°",
                                         sigma3, mohr_coulomb_line, 0));
    if (e.hoek_brown)
        principal.series.push_back(series_of("Hoek–Brown: σci " + mpa(e.hoek_brown->sigma_ci) + " MPa, m " + format_number(e.hoek_brown->m, "%.3g") +
                                                 ", s 1",
                                             sigma3, hoek_brown_line, 1, 2.0f, true));

    render::PlotSpec mohr;
    mohr.title = "Mohr circles at the peak";
    mohr.x_label = "normal stress σ (MPa)";
    mohr.y_label = "shear stress τ (MPa)";
    double widest = 0.0, highest = 0.0;
    for (std::size_t k = 0; k < e.points.size(); ++k) {
        const EnvelopePoint& p = e.points[k];
        if (!p.peaked) continue;
        const double centre = 0.5 * (p.peak_axial + p.confining) / 1e6, radius = 0.5 * (p.peak_axial - p.confining) / 1e6;
        std::vector<double> x, y;
        for (int a = 0; a <= 90; ++a) {
            const double angle = std::numbers::pi * a / 90.0;
            x.push_back(centre - radius * std::cos(angle));
            y.push_back(radius * std::sin(angle));
        }
        widest = std::max(widest, centre + radius);
        highest = std::max(highest, radius);
        mohr.series.push_back(series_of("σ3 " + mpa(p.confining) + " MPa", x, y, 2 + k));
    }
    const MohrCoulombFit& mc = e.mohr_coulomb;
    if (mc.slope > 1.0) {
        // The line up to where it leaves the circles' height behind.
        const double c = mc.cohesion / 1e6, tan_phi = std::tan(mc.friction_angle_deg * std::numbers::pi / 180.0);
        const double end = std::min(widest, std::max(0.0, 1.2 * highest - c) / tan_phi);
        mohr.series.push_back(series_of("τ = c + σ tan φ", {0.0, end}, {c, c + end * tan_phi}, 0, 2.0f, true));
    }
    // A point drawn in no colour makes τ's range σ's times the plot area's shape, so the circles are round.
    render::Series scale = series_of("", {widest}, {0.72 * widest}, 0);
    scale.color = IM_COL32(0, 0, 0, 0);
    scale.points = true;
    mohr.series.push_back(scale);
    write_plots(file, {principal, mohr}, base.output.frame_width * 5 / 4, base.output.frame_height * 5 / 8);
}

void write_envelope_outputs(const Scenario& base, const Envelope& e, const fs::path& folder) {
    std::string csv = "confining_stress_pa,peak_axial_stress_pa,peak_deviatoric_stress_pa,mohr_coulomb_pa,hoek_brown_pa\n";
    json family = json::array();
    for (const EnvelopePoint& p : e.points) {
        csv += format_number(p.confining) + "," + format_number(p.peak_axial) + "," + format_number(p.peak_axial - p.confining) + "," +
               format_number(e.mohr_coulomb.sigma1(p.confining)) + "," + (e.hoek_brown ? format_number(e.hoek_brown->sigma1(p.confining)) : "") + "\n";
        family.push_back({{"confining_pa", p.confining}, {"peak_axial_stress_pa", p.peak_axial}, {"peak_deviatoric_stress_pa", p.peak_axial - p.confining},
                          {"peaked", p.peaked}});
    }
    const MohrCoulombFit& mc = e.mohr_coulomb;
    json result = {{"name", base.name},
                   {"rock", base.material.rock},
                   {"test", "biaxial"},
                   {"specimen", kind_name(base.specimen.kind)},
                   {"family", family},
                   {"failed_runs", e.failed},
                   {"mohr_coulomb", {{"cohesion_pa", mc.cohesion}, {"friction_angle_deg", mc.friction_angle_deg},
                                     {"unconfined_strength_pa", mc.unconfined_strength}, {"slope", mc.slope}, {"rms_pa", mc.rms}}},
                   {"hoek_brown", e.hoek_brown ? json{{"sigma_ci_pa", e.hoek_brown->sigma_ci}, {"m", e.hoek_brown->m}, {"s", 1.0}, {"rms_pa", e.hoek_brown->rms}}
                                               : json(nullptr)},
                   {"better_fit", e.better},
                   {"warnings", e.warnings}};
    write_file_atomically(folder / "envelope.csv", csv);
    write_file_atomically(folder / "result.json", result.dump(2) + "\n");
    write_envelope_plot(base, e, folder / "envelope.png");
}

std::string envelope_html(const Envelope& e) {
    const MohrCoulombFit& mc = e.mohr_coulomb;
    std::string html = "<h2>Strength envelope</h2>\n";
    for (const std::string& warning : e.warnings) html += "<p class=\"bad\"><b>Warning</b>: " + html_escape(warning) + "</p>\n";
    html += "<img src=\"envelope.png\" alt=\"envelope\">\n<table><tr><th>fit</th><th>parameters</th><th>RMS of σ1</th></tr>\n";
    html += "<tr><td>Mohr–Coulomb</td><td>c = " + mpa(mc.cohesion) + " MPa, φ = " + format_number(mc.friction_angle_deg, "%.3g") +
            "°, σ_c = " + mpa(mc.unconfined_strength) + " MPa</td><td>" + mpa(mc.rms) + " MPa</td></tr>\n";
    if (e.hoek_brown)
        html += "<tr><td>Hoek–Brown (intact, s = 1)</td><td>σ_ci = " + mpa(e.hoek_brown->sigma_ci) + " MPa, m = " + format_number(e.hoek_brown->m, "%.3g") +
                "</td><td>" + mpa(e.hoek_brown->rms) + " MPa</td></tr>\n";
    else
        html += "<tr><td>Hoek–Brown</td><td colspan=\"2\">no fit: (σ1 − σ3)² does not grow with σ3 from a positive σ_ci²</td></tr>\n";
    html += "</table>\n<p>The better fit: " + std::string(e.better == "hoek_brown" ? "Hoek–Brown" : "Mohr–Coulomb") +
            ". Data: <a href=\"envelope.csv\">envelope.csv</a>, <a href=\"result.json\">result.json</a>.</p>\n";
    return html;
}

}  // namespace

double HoekBrownFit::sigma1(double sigma3) const { return sigma3 + sigma_ci * std::sqrt(std::max(0.0, m * sigma3 / sigma_ci + 1.0)); }

Envelope fit_envelope(std::vector<EnvelopePoint> points) {
    std::sort(points.begin(), points.end(), [](const EnvelopePoint& a, const EnvelopePoint& b) { return a.confining < b.confining; });
    Envelope e;
    e.points = points;
    std::vector<EnvelopePoint> fitted;
    for (const EnvelopePoint& p : points) {
        if (p.peaked) fitted.push_back(p);
        else
            e.warnings.push_back("σ3 = " + mpa(p.confining) + " MPa reached test.max_strain before its peak (σ1 ≥ " + mpa(p.peak_axial) +
                                 " MPa): left out of the fits; raise test.max_strain");
    }
    if (fitted.size() < 2 || fitted.front().confining == fitted.back().confining)
        throw std::invalid_argument("an envelope needs runs that peaked at two confining stresses at least");
    std::vector<double> s3, s1, deviator_squared;
    for (const EnvelopePoint& p : fitted) {
        s3.push_back(p.confining);
        s1.push_back(p.peak_axial);
        deviator_squared.push_back(std::pow(p.peak_axial - p.confining, 2));
    }
    const Line line = least_squares_line(s3, s1);
    MohrCoulombFit& mc = e.mohr_coulomb;
    mc.unconfined_strength = line.intercept;
    mc.slope = line.slope;
    mc.friction_angle_deg = std::asin((line.slope - 1.0) / (line.slope + 1.0)) * 180.0 / std::numbers::pi;
    mc.cohesion = line.intercept / (2.0 * std::sqrt(line.slope));
    mc.rms = rms_of(mc, fitted);
    if (line.slope <= 1.0)
        e.warnings.push_back("σ1 grows with σ3 by " + format_number(line.slope, "%.3g") + " × σ3, not more than σ3 itself: the strength is "
                             "not frictional and the Mohr–Coulomb c and φ have no physical meaning");
    const Line squared = least_squares_line(s3, deviator_squared);
    if (squared.intercept > 0.0 && squared.slope >= 0.0) {
        HoekBrownFit hb;
        hb.sigma_ci = std::sqrt(squared.intercept);
        hb.m = squared.slope / hb.sigma_ci;
        hb.rms = rms_of(hb, fitted);
        e.hoek_brown = hb;
    }
    e.better = e.hoek_brown && e.hoek_brown->rms < mc.rms ? "hoek_brown" : "mohr_coulomb";
    return e;
}

Envelope run_envelope(const Scenario& base, const std::string& preset, const std::vector<Assignment>& changes, const fs::path& folder,
                      bool quiet) {
    SweepAxis axis{"test.confining", {}, "test.confining"};
    for (double sigma3 : base.test.confining_stresses) axis.values.push_back(format_number(sigma3, "%.10g"));
    const std::vector<SweepMember> members = sweep_members(preset, {axis}, changes);
    Envelope envelope;
    const auto appendix = [&](const std::vector<MemberResult>& results) {
        std::vector<EnvelopePoint> points;
        for (std::size_t m = 0; m < results.size(); ++m)
            if (results[m].error.empty()) {
                const sim::CurveMetrics& curve = results[m].summary.measures.curve;
                const double sigma3 = base.test.confining_stresses[m];
                points.push_back({sigma3, curve.peak_stress + sigma3, peaked_before_max_strain(curve, base)});
            }
        envelope = fit_envelope(points);
        envelope.failed = results.size() - points.size();
        write_envelope_outputs(base, envelope, folder);
        return envelope_html(envelope);
    };
    run_sweep(base, {axis}, members, folder, quiet, {}, appendix);
    return envelope;
}

}  // namespace rockdem::workbench
