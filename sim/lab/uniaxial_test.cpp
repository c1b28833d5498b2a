#include "sim/lab/uniaxial_test.h"

#include "sim/model/model_check.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rockdem::sim {

namespace {

struct Groups {
    std::vector<std::int32_t> top, bottom, left, right;
};

// Grips by role; the side disks are the free disks within a radius of the extreme x that the
// specimen bonded (a loose grain at the side, a genesis packing's floater, measures no width and
// carries no confinement).
Groups find_groups(const DiskModel& d, const Contacts& contacts) {
    std::vector<char> bonded(d.size(), 0);
    for (std::size_t c = 0; c < contacts.size(); ++c)
        if (contacts.state[c].mode != ContactMode::frictional) bonded[contacts.i[c]] = bonded[contacts.j[c]] = 1;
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
        else if (!bonded[k]) continue;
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

// Each side disk's share of the height between `bottom` and `top`: from the midpoint below its
// centre to the midpoint above (the first from `bottom`, the last to `top`), so that the shares
// add up to the whole height however the side's disks are staggered.
std::vector<double> tributary_heights(const DiskModel& d, const std::vector<std::int32_t>& side, double bottom, double top) {
    std::vector<std::size_t> order(side.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d.y0[side[a]] < d.y0[side[b]]; });
    std::vector<double> share(side.size());
    for (std::size_t r = 0; r < order.size(); ++r) {
        const double below = r == 0 ? bottom : 0.5 * (d.y0[side[order[r - 1]]] + d.y0[side[order[r]]]);
        const double above = r + 1 == order.size() ? top : 0.5 * (d.y0[side[order[r]]] + d.y0[side[order[r + 1]]]);
        share[order[r]] = above - below;
    }
    return share;
}

}  // namespace

UniaxialTest::UniaxialTest(Assembly& assembly, const ContactChoice& law, const SolverChoice& solver,
                           const UniaxialProtocol& protocol, const SpecimenFrame& frame, RecordCallback on_record,
                           const RunState* resumed)
    : specimen_(assembly), model_(assembly.model), state_(assembly.state), law_(law), protocol_(protocol), frame_(frame),
      on_record_(std::move(on_record)) {
    if (resumed) {
        if (resumed->implicit != solver.implicit) throw std::invalid_argument("the saved run state is of the other solver");
        if (resumed->model != model_fingerprint(model_)) throw std::invalid_argument("the saved run state is of another specimen");
        check_state_fits(model_, resumed->assembly);
        state_ = resumed->assembly;
        explicit_state_ = resumed->explicit_state;
        implicit_state_ = resumed->implicit_state;
        s_ = resumed->test;
    }
    if (const auto problems = model_problems(assembly, law); !problems.empty()) throw std::invalid_argument(describe_problems(problems));
    const bool biaxial = protocol.confining > 0.0;
    if (biaxial && (model_.walls.size() != 2 || protocol.tension))
        throw std::invalid_argument("a biaxial test compresses between platens (test.loading \"platens\")");
    if (biaxial && solver.implicit)
        throw std::invalid_argument("a biaxial test needs the explicit solver (solver.kind \"explicit\"): the implicit one "
                                    "has no force-controlled boundary for the confining stress yet");
    if (solver.implicit)
        implicit_ = std::make_unique<ImplicitSolver>(model_, state_, implicit_state_, law, solver.implicit_settings, frame.height,
                                                     protocol.tension ? 1.0 : -1.0);
    else
        explicit_ = std::make_unique<ExplicitSolver>(model_, state_, explicit_state_, law, solver.explicit_settings);
    const Groups g = find_groups(model_.disks, state_.contacts);
    top_ = g.top;
    bottom_ = g.bottom;
    left_ = g.left;
    right_ = g.right;
    const DiskModel& md = model_.disks;
    const DiskMotion& d = state_.disks;
    full_speed_ = (protocol_.tension ? 1.0 : -1.0) * protocol_.strain_rate * frame_.height;  // m/s of the top grip
    platens_ = model_.walls.size() == 2;
    if (biaxial) {
        const double bottom = model_.walls[0].y0, top = model_.walls[1].y0;
        tributary_ = tributary_heights(md, left_, bottom, top);
        const std::vector<double> right = tributary_heights(md, right_, bottom, top);
        tributary_.insert(tributary_.end(), right.begin(), right.end());
        confining_fx_.assign(d.size(), 0.0);
        explicit_->set_external_forces(&confining_fx_);
        // The servo's time constant: 20 crossings of the specimen by a compression wave.
        double radius = 0.0, mass = 0.0;
        for (std::size_t k = 0; k < d.size(); ++k) {
            radius += md.radius[k];
            mass += md.mass[k];
        }
        radius /= double(d.size());
        mass *= solver.explicit_settings.density_scaling / double(d.size());
        const double wave_speed = 2.0 * radius * std::sqrt(stiffness_modulus(law_) * model_.thickness / mass);
        servo_time_ = 20.0 * frame_.height / wave_speed;
    }
    if (resumed) {
        if (biaxial) set_confining_forces(confining_target(s_.running.step));
        for (const Crack& c : s_.result.cracks) {
            if (cracked_.size() <= std::size_t(c.contact)) cracked_.resize(std::size_t(c.contact) + 1, 0);
            cracked_[std::size_t(c.contact)] = 1;
        }
        return;
    }
    s_.top_start = platens_ ? model_.walls[1].y0 : mean_of(md.y0, top_);
    s_.bottom_start = platens_ ? model_.walls[0].y0 : mean_of(md.y0, bottom_);
    s_.width_start = mean_of(md.x0, right_) - mean_of(md.x0, left_);
    s_.result.time_step = explicit_ ? explicit_->time_step() : 0.0;
    if (biaxial) {
        s_.confining = true;  // rows are recorded from the start of axial loading
        return;
    }
    if (explicit_ && protocol_.affine_start) start_affine_motion(md.y0, s_.bottom_start, frame_.height);
    record(s_.running);
}

double UniaxialTest::side_width() const { return mean_of(state_.disks.x, right_) - mean_of(state_.disks.x, left_); }

double UniaxialTest::gap_ratio() const {
    return (state_.wall_y[1] - state_.wall_y[0]) / (model_.walls[1].y0 - model_.walls[0].y0);
}

void UniaxialTest::start_affine_motion(const std::vector<double>& y, double bottom, double height) {
    const DiskModel& md = model_.disks;
    DiskMotion& d = state_.disks;
    for (std::size_t k = 0; k < d.size(); ++k) d.vy[k] = md.role[k] == DiskRole::bottom_grip ? 0.0 : full_speed_ * (y[k] - bottom) / height;
}

std::int64_t UniaxialTest::confinement_ramp_steps() const {
    // σ3 reached at the test's own strain rate, as if the packing's modulus were E_n.
    const double strain = protocol_.confining / stiffness_modulus(law_);
    return std::max<std::int64_t>(100, std::int64_t(std::ceil(strain / (protocol_.strain_rate * s_.result.time_step))));
}

double UniaxialTest::confining_target(std::int64_t step) const {
    if (!s_.confining) return protocol_.confining;
    return protocol_.confining * std::min(1.0, double(step) / double(confinement_ramp_steps()));
}

void UniaxialTest::set_confining_forces(double sigma) {
    const double per_height = sigma * model_.thickness * gap_ratio();
    for (std::size_t k = 0; k < left_.size(); ++k) confining_fx_[left_[k]] = per_height * tributary_[k];
    for (std::size_t k = 0; k < right_.size(); ++k) confining_fx_[right_[k]] = -per_height * tributary_[left_.size() + k];
}

double UniaxialTest::confining_stress_held() const {
    // What the specimen pushes back on its sides with: its contacts' resultant on the side disks.
    const double pushed = sum_of(state_.disks.fx, right_) - sum_of(state_.disks.fx, left_);
    return 0.5 * pushed / ((state_.wall_y[1] - state_.wall_y[0]) * model_.thickness);
}

double UniaxialTest::platen_stress() const {
    return 0.5 * (platen_force(state_, 0) - platen_force(state_, 1)) / (frame_.width * model_.thickness);
}

// One step of the confinement: σ3 on the sides, and the top platen servo-controlled to the
// same axial stress (feed-forward of the ramp's rate plus a proportional correction).
void UniaxialTest::confinement_step(std::int64_t step, StepReport& report) {
    const std::int64_t ramp = confinement_ramp_steps();
    const double target = confining_target(step);
    set_confining_forces(target);
    const double dt = s_.result.time_step;
    const double target_rate = step <= ramp ? protocol_.confining / (double(ramp) * dt) : 0.0;
    const double compression = -platen_stress();
    const double compliance = frame_.height / stiffness_modulus(law_);  // m of platen travel per Pa
    const double top_velocity = -compliance * (target_rate + (target - compression) / servo_time_);
    report = explicit_->step(top_velocity, 0.0);
    s_.running.time = double(step) * dt;
    s_.running.confining = confining_stress_held();
    if (step < ramp || step % 10 != 0) return;
    const double off = std::abs(-platen_stress() - protocol_.confining) / protocol_.confining;
    const double unbalanced = unbalanced_force_ratio(model_, state_, &confining_fx_);
    const bool settled = off < 0.005 && unbalanced < protocol_.confinement_tolerance;
    if (settled || step >= 10 * ramp + 20'000) start_axial_loading(step, unbalanced, settled);
}

void UniaxialTest::start_axial_loading(std::int64_t step, double unbalanced, bool settled) {
    Confinement& c = s_.result.confinement;
    c.steps = step;
    c.axial_strain = (gap_ratio() - 1.0) * (model_.walls[1].y0 - model_.walls[0].y0) / frame_.height;
    c.lateral_strain = (side_width() - s_.width_start) / s_.width_start;
    c.axial_stress = -platen_stress();
    c.unbalanced_ratio = unbalanced;
    c.settled = settled;
    s_.confining = false;
    s_.top_start = state_.wall_y[1];
    s_.bottom_start = state_.wall_y[0];
    s_.width_start = side_width();
    if (protocol_.affine_start) start_affine_motion(state_.disks.y, state_.wall_y[0], state_.wall_y[1] - state_.wall_y[0]);
    measure(s_.running);
    record(s_.running);
}

UniaxialTest::~UniaxialTest() = default;

RunState UniaxialTest::checkpoint() const {
    RunState s;
    s.model = model_fingerprint(model_);
    s.assembly = state_;
    s.implicit = implicit_ != nullptr;
    if (implicit_) {
        s.implicit_state = implicit_state_;
        s.implicit_state.factored = implicit_->factored_jacobian();
    } else {
        s.explicit_state = explicit_state_;
    }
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
    const DiskMotion& d = state_.disks;
    if (platens_) {
        row.strain = (state_.wall_y[1] - s_.top_start - (state_.wall_y[0] - s_.bottom_start)) / frame_.height;
        // Biaxial: the deviatoric stress σ1 − σ3, in the sign of compression (tension positive).
        row.stress = platen_stress() + protocol_.confining;
    } else {
        row.strain = (mean_of(d.y, top_) - s_.top_start - (mean_of(d.y, bottom_) - s_.bottom_start)) / frame_.height;
        row.stress = 0.5 * (sum_of(d.fy, bottom_) - sum_of(d.fy, top_)) / (frame_.width * model_.thickness);
    }
    row.lateral_strain = s_.width_start > 0.0 ? (side_width() - s_.width_start) / s_.width_start : 0.0;
    if (!confining_fx_.empty()) row.confining = confining_stress_held();
}

void UniaxialTest::add_cracks(std::int64_t step) {
    const Contacts& c = state_.contacts;
    const DiskModel& md = model_.disks;
    cracked_.resize(c.size(), 0);
    for (std::size_t k = 0; k < c.size(); ++k) {
        const ContactMode mode = c.state[k].mode;
        if (cracked_[k] || (mode != ContactMode::broken_tension && mode != ContactMode::broken_shear)) continue;
        cracked_[k] = 1;
        const std::int32_t i = c.i[k], j = c.j[k];
        s_.result.cracks.push_back({std::int32_t(k), step, s_.running.strain, 0.5 * (md.x0[i] + md.x0[j]), 0.5 * (md.y0[i] + md.y0[j]),
                                    mode == ContactMode::broken_tension});
    }
}

void UniaxialTest::record(MacroRow row) {
    if (explicit_) {  // the implicit solver's states are static
        const double stored = law_.kind == LawKind::parallel_bond ? explicit_->stored_energy() : strain_energy(model_, state_, params_);
        row.kinetic_ratio = stored > 0.0 ? explicit_->kinetic_energy() / stored : 0.0;
    }
    row.unbalanced_ratio = unbalanced_force_ratio(model_, state_, confining_fx_.empty() ? nullptr : &confining_fx_);
    s_.result.rows.push_back(row);
    if (on_record_) on_record_(row, specimen_);
}

void UniaxialTest::set_grip_speed_factor(double factor) {
    if (implicit_) throw std::invalid_argument("custom grip speeds need the explicit solver (solver.kind \"explicit\")");
    if (!std::isfinite(factor)) throw std::invalid_argument("the grip speed factor must be finite");
    speed_factor_ = factor;
}

bool UniaxialTest::step() {
    if (!s_.result.stopped_because.empty()) return false;
    const std::int64_t step = ++s_.running.step;
    StepReport report;
    if (s_.confining) {
        confinement_step(step, report);
        add_events(s_.running, report);
        if (report.first_broken_contact >= 0) add_cracks(step);
        if (const std::int32_t bad = step % 64 == 0 ? first_non_finite_disk(state_.disks) : -1; bad >= 0) {
            s_.result.non_finite_disk = bad;
            s_.result.stopped_because = "non-finite state";
        } else if (step >= protocol_.max_steps) {
            s_.result.stopped_because = "max_steps (in the confinement)";
        }
        if (stopped()) {
            s_.result.steps = step;
            record(s_.running);
        }
        return !stopped();
    }
    const std::int64_t loading_step = step - s_.result.confinement.steps;
    const double ramp = protocol_.affine_start || protocol_.ramp_steps <= 0
                            ? 1.0 : std::min(1.0, double(loading_step) / double(protocol_.ramp_steps));
    const double strain_before = s_.running.strain;
    if (!confining_fx_.empty()) set_confining_forces(protocol_.confining);
    if (implicit_) {
        const LoadStep load = implicit_->advance();
        report = load.events;
        s_.running.control = load.control;
        s_.running.iterations = load.iterations;
        s_.result.newton_iterations += load.iterations;
        s_.result.relaxation_steps += load.relaxation_steps;
        s_.result.capped_relaxations += load.capped_relaxations;
        s_.result.factorizations = implicit_->factorizations();
        s_.result.multigrid_builds = implicit_->multigrid_builds();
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
    if (broke) add_cracks(step);
    if (broke && s_.result.first_crack.step < 0) {
        const std::int32_t c = report.first_broken_contact;
        const DiskModel& md = model_.disks;
        const std::int32_t i = state_.contacts.i[c], j = state_.contacts.j[c];
        s_.result.first_crack = {step, c, 0.5 * (md.x0[i] + md.x0[j]), 0.5 * (md.y0[i] + md.y0[j]), s_.running.strain,
                               state_.contacts.state[c].mode == ContactMode::broken_tension};
    }

    const bool below = protocol_.stop_fraction > 0.0 && std::abs(s_.running.strain) > std::abs(s_.result.peak.strain) &&
                       std::abs(s_.running.stress) < protocol_.stop_fraction * std::abs(s_.result.peak.stress);
    s_.below_since = below ? (s_.below_since < 0 ? step : s_.below_since) : -1;

    const bool still = implicit_ && s_.running.strain == strain_before;
    s_.still_since = still ? (s_.still_since < 0 ? step : s_.still_since) : -1;

    const std::int32_t bad = implicit_ || step % 64 == 0 || broke ? first_non_finite_disk(state_.disks) : -1;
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

UniaxialResult run_uniaxial(Assembly& a, const ContactChoice& law, const SolverChoice& solver,
                            const UniaxialProtocol& protocol, const SpecimenFrame& frame, const RecordCallback& on_record) {
    UniaxialTest test(a, law, solver, protocol, frame, on_record);
    while (test.step()) {
    }
    return test.finish();
}

}  // namespace rockdem::sim
