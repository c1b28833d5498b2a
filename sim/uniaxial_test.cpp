#include "uniaxial_test.h"

#include <algorithm>
#include <cmath>

namespace rockdem::sim {

namespace {

struct Groups {
    std::vector<std::int32_t> top, bottom, left, right;
};

// Grips by role; the side disks are the free disks within a radius of the extreme x.
Groups find_groups(const Disks& d) {
    Groups g;
    double x_min = 1e300, x_max = -1e300;
    for (std::size_t k = 0; k < d.size(); ++k) {
        x_min = std::min(x_min, d.x0[k] - d.radius[k]);
        x_max = std::max(x_max, d.x0[k] + d.radius[k]);
    }
    for (std::size_t k = 0; k < d.size(); ++k) {
        const auto i = std::int32_t(k);
        if (d.role[k] == DiskRole::top_grip) g.top.push_back(i);
        else if (d.role[k] == DiskRole::bottom_grip) g.bottom.push_back(i);
        else if (d.x0[k] - 2.0 * d.radius[k] < x_min) g.left.push_back(i);
        else if (d.x0[k] + 2.0 * d.radius[k] > x_max) g.right.push_back(i);
    }
    return g;
}

double mean_of(const std::vector<double>& v, const std::vector<std::int32_t>& ids) {
    double s = 0.0;
    for (std::int32_t k : ids) s += v[k];
    return ids.empty() ? 0.0 : s / double(ids.size());
}

double sum_of(const std::vector<double>& v, const std::vector<std::int32_t>& ids) {
    double s = 0.0;
    for (std::int32_t k : ids) s += v[k];
    return s;
}

}  // namespace

UniaxialResult run_uniaxial(Assembly& a, const ContactParams& params, const ExplicitSettings& settings,
                            const UniaxialProtocol& protocol, const SpecimenFrame& frame,
                            const std::function<void(const MacroRow&, const Assembly&)>& on_record) {
    ExplicitSolver solver(a, params, settings);
    const Groups g = find_groups(a.disks);
    const Disks& d = a.disks;
    const double dt = solver.time_step();
    const double direction = protocol.tension ? 1.0 : -1.0;
    const double full_speed = direction * protocol.strain_rate * frame.height;  // m/s of the top grip
    const bool platens = a.walls.size() == 2;
    const double top0 = platens ? a.walls[1].y0 : mean_of(d.y0, g.top);
    const double bottom0 = platens ? a.walls[0].y0 : mean_of(d.y0, g.bottom);
    const double width0 = mean_of(d.x0, g.right) - mean_of(d.x0, g.left);
    const double section = frame.width * a.thickness;

    if (protocol.affine_start) {
        Disks& moving = a.disks;
        for (std::size_t k = 0; k < moving.size(); ++k)
            moving.vy[k] = moving.role[k] == DiskRole::bottom_grip ? 0.0 : full_speed * (moving.y0[k] - bottom0) / frame.height;
    }

    UniaxialResult result;
    result.time_step = dt;
    MacroRow running;  // cumulative event counts and the light measures of every step
    const auto measure = [&](MacroRow& row) {
        if (platens) {
            row.strain = (a.walls[1].y - top0 - (a.walls[0].y - bottom0)) / frame.height;
            row.stress = 0.5 * (solver.wall_force(0) - solver.wall_force(1)) / section;
        } else {
            row.strain = (mean_of(d.y, g.top) - top0 - (mean_of(d.y, g.bottom) - bottom0)) / frame.height;
            row.stress = 0.5 * (sum_of(d.fy, g.bottom) - sum_of(d.fy, g.top)) / section;
        }
        row.lateral_strain = width0 > 0.0 ? (mean_of(d.x, g.right) - mean_of(d.x, g.left) - width0) / width0 : 0.0;
    };
    const auto record = [&](MacroRow row) {
        const double stored = solver.strain_energy();
        row.kinetic_ratio = stored > 0.0 ? solver.kinetic_energy() / stored : 0.0;
        row.unbalanced_ratio = solver.unbalanced_force_ratio();
        result.rows.push_back(row);
        if (on_record) on_record(row, a);
    };
    record(running);

    std::int64_t below_since = -1;  // first step of the current run of post-peak steps below stop_fraction
    for (std::int64_t step = 1;; ++step) {
        const double ramp = protocol.affine_start || protocol.ramp_steps <= 0
                                ? 1.0 : std::min(1.0, double(step) / double(protocol.ramp_steps));
        const StepReport report = solver.step(full_speed * ramp, 0.0);
        running.step = step;
        running.time = double(step) * dt;
        running.yielded += report.yielded;
        running.softened += report.softened;
        running.broken_tension += report.broken_tension;
        running.broken_shear += report.broken_shear;
        running.reclosed += report.reclosed;
        measure(running);
        if (std::abs(running.stress) > std::abs(result.peak.stress)) result.peak = running;
        const bool broke = report.first_broken_contact >= 0;
        if (broke && result.first_crack.step < 0) {
            const std::int32_t c = report.first_broken_contact;
            const ContactState& s = a.contacts.state[c];
            const std::int32_t i = a.contacts.i[c], j = a.contacts.j[c];
            result.first_crack = {step, c, 0.5 * (d.x0[i] + d.x0[j]), 0.5 * (d.y0[i] + d.y0[j]), running.strain,
                                  s.mode == ContactMode::broken_tension};
        }

        const bool below = protocol.stop_fraction > 0.0 && std::abs(running.strain) > std::abs(result.peak.strain) &&
                           std::abs(running.stress) < protocol.stop_fraction * std::abs(result.peak.stress);
        below_since = below ? (below_since < 0 ? step : below_since) : -1;

        const std::int32_t bad = step % 64 == 0 || broke ? solver.first_non_finite_disk() : -1;
        std::string stop;
        if (bad >= 0) {
            result.non_finite_disk = bad;
            stop = "non-finite state";
        } else if (std::abs(running.strain) >= protocol.max_strain) {
            stop = "max_strain";
        } else if (below_since >= 0 && step - below_since >= protocol.stop_hold_steps) {
            stop = "post-peak stress below stop_fraction";
        } else if (step >= protocol.max_steps) {
            stop = "max_steps";
        }
        if (step % protocol.record_every == 0 || broke || !stop.empty()) record(running);
        if (!stop.empty()) {
            result.stopped_because = stop;
            result.steps = step;
            break;
        }
    }
    // The peak joins the recorded rows, with the energy measures of the last row before it.
    auto after = std::find_if(result.rows.begin(), result.rows.end(), [&](const MacroRow& r) { return r.step >= result.peak.step; });
    if (after != result.rows.begin()) {
        result.peak.kinetic_ratio = (after - 1)->kinetic_ratio;
        result.peak.unbalanced_ratio = (after - 1)->unbalanced_ratio;
    }
    if (after == result.rows.end() || after->step != result.peak.step) result.rows.insert(after, result.peak);
    return result;
}

}  // namespace rockdem::sim
