#include "workbench/run/excavation_run.h"

#include "workbench/run/specimen.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace rockdem::workbench {

namespace {

constexpr double degrees = 180.0 / std::numbers::pi;

double mean_radius(const sim::DiskModel& d) {
    double sum = 0.0;
    for (double r : d.radius) sum += r;
    return sum / double(std::max<std::size_t>(d.size(), 1));
}

// Kirsch's solution against the packing round a circular opening at `centre` of radius a.
KirschComparison compare_with_kirsch(const Scenario& scenario, const sim::Assembly& a, const sim::ExcavationResult& result, sim::Point centre,
                                     double radius, double disk_radius) {
    const sim::StressTensor& far = scenario.test.excavation.in_situ;
    const sim::DiskModel& d = a.model.disks;
    KirschComparison k;
    k.radius = radius;
    for (std::int32_t w : result.wall) k.wall_radius += std::hypot(d.x0[std::size_t(w)] - centre.x, d.y0[std::size_t(w)] - centre.y) - d.radius[std::size_t(w)];
    k.wall_radius /= double(std::max<std::size_t>(result.wall.size(), 1));
    // The first two rings of disks at the wall, ±10° about the line across σ1 (where Kirsch's hoop stress is 3σ1 − σ3).
    const sim::PrincipalStress principal = sim::principal_stresses(far);
    const double across = principal.major_angle + 0.5 * std::numbers::pi, half_width = 10.0 / degrees;
    k.band = 4.0 * disk_radius;
    const sim::StressTensor rings = sim::sector_stress(a.model, a.state, centre.x, centre.y, k.wall_radius, k.wall_radius + k.band, across,
                                                       half_width, &k.wall_contacts);
    k.wall_hoop = sim::polar_components(rings, across).tt;
    k.band_kirsch = sim::polar_components(sim::kirsch_sector_average(far, k.wall_radius, k.wall_radius, k.wall_radius + k.band, across, half_width),
                                          across).tt;
    k.wall_kirsch = 3.0 * principal.major - principal.minor;
    // Radial lines across σ1, along it, and between; circles of 4 R̄ from the wall to the outline.
    const sim::Region& region = *scenario.specimen.region;
    const double circle = 4.0 * disk_radius;
    for (const double angle : {across, principal.major_angle, principal.major_angle + 0.25 * std::numbers::pi}) {
        for (double r = k.wall_radius + circle;; r += circle) {
            const double x = centre.x + r * std::cos(angle), y = centre.y + r * std::sin(angle);
            if (!sim::region_holds(region, x, y, circle + 2.0 * disk_radius)) break;
            ProfilePoint p;
            p.angle_deg = std::remainder(angle * degrees, 360.0);
            p.radius = r;
            const sim::AverageStress s = sim::average_stress(a.model, a.state, x, y, circle);
            p.contacts = s.contacts;
            p.measured = sim::polar_components({s.xx, s.yy, s.xy}, angle);
            p.kirsch = sim::kirsch_stress(far, k.wall_radius, r, angle);
            const double scale = std::max({std::abs(p.kirsch.rr), std::abs(p.kirsch.tt), std::abs(p.kirsch.rt)});
            p.error = std::max({std::abs(p.measured.rr - p.kirsch.rr), std::abs(p.measured.tt - p.kirsch.tt), std::abs(p.measured.rt - p.kirsch.rt)}) / scale;
            if (r >= 2.0 * k.wall_radius) k.profile_error_beyond_two_radii = std::max(k.profile_error_beyond_two_radii, p.error);
            k.profile.push_back(p);
        }
    }
    return k;
}

DamageMeasures damage_of(const sim::ExcavationResult& result, const std::optional<sim::Point>& centre, double radius) {
    DamageMeasures m;
    double c = 0.0, s = 0.0;
    for (const sim::Crack& crack : result.cracks) {
        (crack.tension ? m.broken_tension : m.broken_shear) += 1;
        if (!centre) continue;
        const double dx = crack.x - centre->x, dy = crack.y - centre->y;
        m.depth = std::max(m.depth, std::hypot(dx, dy) - radius);
        const double phi = std::atan2(dy, dx);
        c += std::cos(2.0 * phi);
        s += std::sin(2.0 * phi);
    }
    if (!result.cracks.empty() && centre) {
        m.notch_angle_deg = 0.5 * std::atan2(s, c) * degrees;
        m.notch_concentration = std::hypot(c, s) / double(result.cracks.size());
    }
    return m;
}

}  // namespace

ExcavationRun run_excavation_test(const Scenario& scenario, const std::function<void(const sim::Assembly&, const std::string&)>& on_state) {
    const auto began = std::chrono::steady_clock::now();
    ExcavationRun run;
    BuiltSpecimen built = build_specimen(scenario, 0);
    sim::Assembly& a = built.assembly;
    run.porosity = built.porosity;
    run.disks_built = a.size();
    run.contacts_built = a.state.contacts.size();
    const double disk_radius = mean_radius(a.model.disks);
    const sim::Region& region = *scenario.specimen.region;
    const sim::PerimeterShares outline = sim::perimeter_shares(a.model.disks, region.outline, 2.0 * disk_radius, true);
    run.outline_disks = outline.disk.size();
    for (const auto& [name, polygon] : scenario.specimen.groups) run.groups.emplace_back(name, sim::disks_inside(a.model.disks, polygon).size());
    run.sample_radius = 6.0 * disk_radius;
    const auto installed = [&](const sim::Assembly& state) {
        run.installed = sim::sample_stress(state.model, state.state, region, run.sample_radius, run.sample_radius, 2.0 * disk_radius);
        if (on_state) on_state(state, "installed");
    };
    run.result = sim::run_excavation(a, contact_choice(scenario, 0), solver_choice(scenario), scenario.test.excavation, outline, installed);
    const std::optional<sim::Point>& centre = scenario.test.opening_centre;
    if (centre && run.result.stopped_because == "done")
        run.kirsch = compare_with_kirsch(scenario, a, run.result, *centre, scenario.test.opening_radius, disk_radius);
    run.damage = damage_of(run.result, centre, scenario.test.opening_radius);
    if (on_state) on_state(a, "final");
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return run;
}

}  // namespace rockdem::workbench
