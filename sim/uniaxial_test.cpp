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
    if (const auto problems = model_problems(resumed ? resumed->assembly : assembly, params); !problems.empty())
        throw std::invalid_argument(describe_problems(problems));
    if (resumed) {
        if (resumed->implicit != solver.implicit) throw std::invalid_argument("the saved run state is of the other solver");
        a_ = resumed->assembly;
        running_ = resumed->test.running;
        below_since_ = resumed->test.below_since;
        path_length_ = resumed->test.path_length;
        result_ = resumed->test.result;
    }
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
    result_.time_step = explicit_ ? explicit_->time_step() : 0.0;
    record(running_);
}

UniaxialTest::~UniaxialTest() = default;

RunState UniaxialTest::checkpoint() const {
    RunState s;
    s.assembly = a_;
    s.implicit = implicit_ != nullptr;
    if (implicit_) s.implicit_state = implicit_->state();
    else s.explicit_state = explicit_->state();
    s.test = {running_, below_since_, path_length_, result_};
    return s;
}

void UniaxialTest::interrupt() {
    if (stopped()) return;
    if (result_.rows.empty() || result_.rows.back().step != running_.step) record(running_);
    result_.stopped_because = "interrupted";
    result_.steps = running_.step;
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
    result_.rows.push_back(row);
    if (on_record_) on_record_(row, a_);
}

bool UniaxialTest::step() {
    if (!result_.stopped_because.empty()) return false;
    const std::int64_t step = ++running_.step;
    const double ramp = protocol_.affine_start || protocol_.ramp_steps <= 0
                            ? 1.0 : std::min(1.0, double(step) / double(protocol_.ramp_steps));
    const double strain_before = running_.strain;
    StepReport report;
    if (implicit_) {
        const LoadStep load = implicit_->advance();
        report = load.events;
        running_.control = load.control;
        running_.iterations = load.iterations;
        result_.newton_iterations += load.iterations;
        result_.relaxation_steps += load.relaxation_steps;
        result_.factorizations = implicit_->factorizations();
        result_.evaluations = implicit_->evaluations();
    } else {
        report = explicit_->step(full_speed_ * ramp, 0.0);
        running_.time = double(step) * result_.time_step;
    }
    running_.unstable = report.unstable;
    add_events(running_, report);
    measure(running_);
    if (implicit_) {
        path_length_ += std::abs(running_.strain - strain_before);
        running_.time = path_length_ / protocol_.strain_rate;
    }
    if (std::abs(running_.stress) > std::abs(result_.peak.stress)) result_.peak = running_;
    const bool broke = report.first_broken_contact >= 0;
    if (broke && result_.first_crack.step < 0) {
        const std::int32_t c = report.first_broken_contact;
        const Disks& d = a_.disks;
        const std::int32_t i = a_.contacts.i[c], j = a_.contacts.j[c];
        result_.first_crack = {step, c, 0.5 * (d.x0[i] + d.x0[j]), 0.5 * (d.y0[i] + d.y0[j]), running_.strain,
                               a_.contacts.state[c].mode == ContactMode::broken_tension};
    }

    const bool below = protocol_.stop_fraction > 0.0 && std::abs(running_.strain) > std::abs(result_.peak.strain) &&
                       std::abs(running_.stress) < protocol_.stop_fraction * std::abs(result_.peak.stress);
    below_since_ = below ? (below_since_ < 0 ? step : below_since_) : -1;

    const std::int32_t bad = implicit_ || step % 64 == 0 || broke ? first_non_finite_disk(a_.disks) : -1;
    std::string stop;
    if (bad >= 0) {
        result_.non_finite_disk = bad;
        stop = "non-finite state";
    } else if (std::abs(running_.strain) >= protocol_.max_strain) {
        stop = "max_strain";
    } else if (below_since_ >= 0 && (implicit_ || step - below_since_ >= protocol_.stop_hold_steps)) {
        // A static solution has no passing transients: the implicit test stops at once.
        stop = "post-peak stress below stop_fraction";
    } else if (step >= protocol_.max_steps) {
        stop = "max_steps";
    }
    if (implicit_ || step % protocol_.record_every == 0 || broke || !stop.empty()) record(running_);
    if (!stop.empty()) {
        result_.stopped_because = stop;
        result_.steps = step;
        return false;
    }
    return true;
}

UniaxialResult UniaxialTest::finish() {
    UniaxialResult result = result_;
    if (result.steps == 0) result.steps = running_.step;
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
