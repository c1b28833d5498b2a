#include "uniaxial_test.h"

#include "model_check.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

// The step's events added to the row's running totals.
void add_events(MacroRow& row, const StepReport& r) {
    row.yielded += r.yielded;
    row.softened += r.softened;
    row.broken_tension += r.broken_tension;
    row.broken_shear += r.broken_shear;
    row.reclosed += r.reclosed;
}

double sum_of(const std::vector<double>& v, const std::vector<std::int32_t>& ids) {
    double s = 0.0;
    for (std::int32_t k : ids) s += v[k];
    return s;
}

}  // namespace

UniaxialTest::UniaxialTest(Assembly& assembly, const ContactParams& params, const SolverChoice& solver,
                           const UniaxialProtocol& protocol, const SpecimenFrame& frame, RecordCallback on_record,
                           const RunState* resumed)
    : a_(assembly), params_(params), protocol_(protocol), frame_(frame), on_record_(std::move(on_record)) {
    if (resumed) {
        if (resumed->implicit != solver.implicit) throw std::invalid_argument("the saved run state is of the other solver");
        if (resumed->model != model_fingerprint(assembly)) throw std::invalid_argument("the saved run state is of another specimen");
        restore(a_, resumed->assembly);
        s_ = resumed->test;
    }
    if (const auto problems = model_problems(assembly, params); !problems.empty()) throw std::invalid_argument(describe_problems(problems));
    if (solver.implicit)
        implicit_ = std::make_unique<ImplicitSolver>(assembly, params, solver.implicit_settings, frame.height, protocol.tension ? 1.0 : -1.0,
                                                     resumed ? &resumed->implicit_state : nullptr);
    else
        explicit_ = std::make_unique<ExplicitSolver>(assembly, params, solver.explicit_settings, resumed ? &resumed->explicit_state : nullptr);
    const Groups g = find_groups(a_.disks);
    top_ = g.top;
    bottom_ = g.bottom;
    left_ = g.left;
    right_ = g.right;
    const Disks& d = a_.disks;
    full_speed_ = (protocol_.tension ? 1.0 : -1.0) * protocol_.strain_rate * frame_.height;  // m/s of the top grip
    platens_ = a_.walls.size() == 2;
    top0_ = platens_ ? a_.walls[1].y0 : mean_of(d.y0, top_);
    bottom0_ = platens_ ? a_.walls[0].y0 : mean_of(d.y0, bottom_);
    width0_ = mean_of(d.x0, right_) - mean_of(d.x0, left_);
    if (resumed) return;
    if (explicit_ && protocol_.affine_start) {
        Disks& moving = a_.disks;
        for (std::size_t k = 0; k < moving.size(); ++k)
            moving.vy[k] = moving.role[k] == DiskRole::bottom_grip ? 0.0 : full_speed_ * (moving.y0[k] - bottom0_) / frame_.height;
    }
    s_.result.time_step = explicit_ ? explicit_->time_step() : 0.0;
    record(s_.running);
}

UniaxialTest::~UniaxialTest() = default;

RunState UniaxialTest::checkpoint() const {
    RunState s;
    s.model = model_fingerprint(a_);
    s.assembly = state_of(a_);
    s.implicit = implicit_ != nullptr;
    if (implicit_) s.implicit_state = implicit_->state();
    else s.explicit_state = explicit_->state();
    s.test = s_;
    return s;
}

void UniaxialTest::interrupt() {
    if (stopped()) return;
    if (s_.result.rows.empty() || s_.result.rows.back().step != s_.running.step) record(s_.running);
    s_.result.stopped_because = "interrupted";
    s_.result.steps = s_.running.step;
}

void UniaxialTest::measure(MacroRow& row) const {
    const Disks& d = a_.disks;
    const double section = frame_.width * a_.thickness;
    if (platens_) {
        row.strain = (a_.walls[1].y - top0_ - (a_.walls[0].y - bottom0_)) / frame_.height;
        row.stress = 0.5 * (platen_force(a_, 0) - platen_force(a_, 1)) / section;
    } else {
        row.strain = (mean_of(d.y, top_) - top0_ - (mean_of(d.y, bottom_) - bottom0_)) / frame_.height;
        row.stress = 0.5 * (sum_of(d.fy, bottom_) - sum_of(d.fy, top_)) / section;
    }
    row.lateral_strain = width0_ > 0.0 ? (mean_of(d.x, right_) - mean_of(d.x, left_) - width0_) / width0_ : 0.0;
}

void UniaxialTest::record(MacroRow row) {
    const double stored = strain_energy(a_, params_);
    row.kinetic_ratio = explicit_ && stored > 0.0 ? explicit_->kinetic_energy() / stored : 0.0;
    row.unbalanced_ratio = unbalanced_force_ratio(a_);
    s_.result.rows.push_back(row);
    if (on_record_) on_record_(row, a_);
}

void UniaxialTest::set_grip_speed_factor(double factor) {
    if (implicit_) throw std::invalid_argument("custom grip speeds need the explicit solver (solver.kind \"explicit\")");
    if (!std::isfinite(factor)) throw std::invalid_argument("the grip speed factor must be finite");
    speed_factor_ = factor;
}

bool UniaxialTest::step() {
    if (!s_.result.stopped_because.empty()) return false;
    const std::int64_t step = ++s_.running.step;
    const double ramp = protocol_.affine_start || protocol_.ramp_steps <= 0
                            ? 1.0 : std::min(1.0, double(step) / double(protocol_.ramp_steps));
    const double strain_before = s_.running.strain;
    StepReport report;
    if (implicit_) {
        const LoadStep load = implicit_->advance();
        report = load.events;
        s_.running.control = load.control;
        s_.running.iterations = load.iterations;
        s_.result.newton_iterations += load.iterations;
        s_.result.relaxation_steps += load.relaxation_steps;
        s_.result.factorizations = implicit_->factorizations();
        s_.result.evaluations = implicit_->evaluations();
    } else {
        report = explicit_->step(full_speed_ * ramp * speed_factor_, 0.0);
        s_.running.time = double(step) * s_.result.time_step;
    }
    s_.running.unstable = report.unstable;
    add_events(s_.running, report);
    measure(s_.running);
    if (implicit_) {
        s_.path_length += std::abs(s_.running.strain - strain_before);
        s_.running.time = s_.path_length / protocol_.strain_rate;
    }
    if (std::abs(s_.running.stress) > std::abs(s_.result.peak.stress)) s_.result.peak = s_.running;
    const bool broke = report.first_broken_contact >= 0;
    if (broke && s_.result.first_crack.step < 0) {
        const std::int32_t c = report.first_broken_contact;
        const Disks& d = a_.disks;
        const std::int32_t i = a_.contacts.i[c], j = a_.contacts.j[c];
        s_.result.first_crack = {step, c, 0.5 * (d.x0[i] + d.x0[j]), 0.5 * (d.y0[i] + d.y0[j]), s_.running.strain,
                               a_.contacts.state[c].mode == ContactMode::broken_tension};
    }

    const bool below = protocol_.stop_fraction > 0.0 && std::abs(s_.running.strain) > std::abs(s_.result.peak.strain) &&
                       std::abs(s_.running.stress) < protocol_.stop_fraction * std::abs(s_.result.peak.stress);
    s_.below_since = below ? (s_.below_since < 0 ? step : s_.below_since) : -1;

    const bool still = implicit_ && s_.running.strain == strain_before;
    s_.still_since = still ? (s_.still_since < 0 ? step : s_.still_since) : -1;

    const std::int32_t bad = implicit_ || step % 64 == 0 || broke ? first_non_finite_disk(a_.disks) : -1;
    std::string stop;
    if (bad >= 0) {
        s_.result.non_finite_disk = bad;
        stop = "non-finite state";
    } else if (s_.still_since >= 0 && step - s_.still_since >= no_progress_steps) {
        stop = no_progress;
    } else if (std::abs(s_.running.strain) >= protocol_.max_strain) {
        stop = "max_strain";
    } else if (s_.below_since >= 0 && (implicit_ || step - s_.below_since >= protocol_.stop_hold_steps)) {
        // A static solution has no passing transients: the implicit test stops at once.
        stop = "post-peak stress below stop_fraction";
    } else if (step >= protocol_.max_steps) {
        stop = "max_steps";
    }
    if (implicit_ || step % protocol_.record_every == 0 || broke || !stop.empty()) record(s_.running);
    if (!stop.empty()) {
        s_.result.stopped_because = stop;
        s_.result.steps = step;
        return false;
    }
    return true;
}

UniaxialResult UniaxialTest::finish() {
    UniaxialResult result = s_.result;
    if (result.steps == 0) result.steps = s_.running.step;
    // The peak joins the recorded rows, with the energy measures of the last row before it.
    auto after = std::find_if(result.rows.begin(), result.rows.end(), [&](const MacroRow& r) { return r.step >= result.peak.step; });
    if (after != result.rows.begin()) {
        result.peak.kinetic_ratio = (after - 1)->kinetic_ratio;
        result.peak.unbalanced_ratio = (after - 1)->unbalanced_ratio;
    }
    if (after == result.rows.end() || after->step != result.peak.step) result.rows.insert(after, result.peak);
    return result;
}

UniaxialResult run_uniaxial(Assembly& a, const ContactParams& params, const SolverChoice& solver,
                            const UniaxialProtocol& protocol, const SpecimenFrame& frame, const RecordCallback& on_record) {
    UniaxialTest test(a, params, solver, protocol, frame, on_record);
    while (test.step()) {
    }
    return test.finish();
}

}  // namespace rockdem::sim
