// The implicit solver's path controller: displacement steps that land on softening limits,
// opening control across snap-backs, dynamic-relaxation jumps where Newton finds no path,
// and the bookkeeping of an accepted step (implicit_solver.h).
#include "sim/solvers/implicit/implicit_solver_linear.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace rockdem::sim {

namespace {

// Whether this occasion to try something that has failed `failures` times in a row is
// skipped: after k failures the next 2^k − 1 occasions are (`skipped` counts them).
bool skip_after_failures(std::int32_t failures, std::int32_t& skipped) {
    const std::int32_t skips = failures > 0 ? (1 << std::min(failures, 10)) - 1 : 0;
    if (skipped < skips) {
        ++skipped;
        return true;
    }
    skipped = 0;
    return false;
}

// Whether a solve after a cut got no nearer equilibrium than the failed solve before it, whose
// lowest merit was `before` (0: none): half of it not reached.
bool no_nearer(const NewtonOutcome& o, double before) { return before > 0.0 && std::isfinite(o.best_merit) && o.best_merit > 0.5 * before; }

}  // namespace

// The bonded contact furthest along its loading branch: the largest α, then the highest
// stress over strength; the lowest index among equals.
std::int32_t ImplicitSolver::most_damaged_contact(const std::vector<ContactState>* states) const {
    // A law without a softening branch has nothing for opening control to follow.
    if (!with_law([](const auto& law) { return std::decay_t<decltype(law)>::has_softening_branch; })) return -1;
    const Contacts& c = state_.contacts;
    const std::vector<ContactState>& state = states ? *states : c.state;
    std::int32_t best = -1;
    double best_alpha = 0.0, best_ratio = 0.0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const ContactState& s = state[k];
        if (!is_bonded(s.mode) || sign_ * s.normal_stress < 0.0) continue;
        const double alpha = sign_ > 0 ? s.alpha_tension : s.alpha_compression;
        const double strength = sign_ > 0 ? tension_yield(params_, s.alpha_tension) : compression_yield(params_, s.alpha_compression);
        const double ratio = strength > 0.0 ? std::abs(s.normal_stress) / strength : 0.0;
        if (alpha > best_alpha || (alpha == best_alpha && ratio > best_ratio)) {
            best = std::int32_t(k);
            best_alpha = alpha;
            best_ratio = ratio;
        }
    }
    return best;
}

// How many more steps like the last one (as a fraction) until the first contact reaches a
// limit from which its law softens or breaks (law_step.h): the response is linear up to it, so
// a step of that size lands on the limit.
double ImplicitSolver::steps_to_next_limit(double at_least) const {
    return with_law([&](const auto& law) {
        const auto& now = states_of(state_.contacts, law);
        const auto& before = states_of(run_.converged, law);
        double next = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < now.size(); ++k) next = std::min(next, law.steps_to_limit(k, now[k], before[k], at_least));
        return next;
    });
}

// The elastic-limit strain σ_T/E_n: opening steps are fractions of a contact's opening there.
double ImplicitSolver::elastic_limit_strain() const { return params_.tension_strength / params_.normal_modulus; }

bool ImplicitSolver::try_displacement_step(LoadStep& out) {
    double h = run_.path.step;
    // A hair short of the limit, so that round-off cannot carry it over.
    const double limit = run_.path.limit_fraction * std::abs(run_.path.last_increment.empty() ? 0.0 : run_.path.last_increment.back()) / height_ * (1.0 - 1e-9);
    const bool landing = limit >= settings_.min_step && limit < h;
    if (landing) h = limit;
    // Landing on a limit, the quadratic predictor is not used: its error (about 1e-8 of the
    // step) exceeds the hair, and Newton started past the limit of the Tako lattice's rows
    // converged onto the softened branch (1.0 MPa at the 3.0 MPa peak's strain, the peak 3.6 %
    // low). The secant's error had kept on the elastic side.
    const NewtonOutcome o = attempt_displacement(run_.lambda + sign_ * h * height_, !landing);
    ++out.attempts;
    // A load drop of over a tenth in one step that no contact's law snapped for is a
    // structural snap-back: the grip cannot follow it, the opening of a contact can.
    // On the homogeneous branch the drop is the law's own softening, which the grip follows.
    const double force = grip_force();
    if (o.converged && o.unstable == 0 && !settings_.homogeneous_post_peak && std::abs(force) < 0.9 * std::abs(run_.path.last_force) &&
        (run_.path.controlled = most_damaged_contact(&run_.converged.contacts)) >= 0) {
        restore_converged();
        switch_to_opening();
        return false;
    }
    if (o.converged) {
        if (run_.path.after_relaxation) run_.path.failed_tries = 0;
        run_.path.after_relaxation = false;
        out.control = PathControl::displacement;
        out.iterations = o.iterations;
        out.residual_ratio = o.residual_ratio;
        out.events = o.events;
        if (o.iterations <= 3) run_.path.step = std::min(settings_.max_step, 1.5 * run_.path.step);
        else if (o.iterations > 8) run_.path.step = std::max(settings_.min_step, 0.5 * run_.path.step);
        return true;
    }
    // A cut of the step tried: where it had landed on a limit, a cut of run_.path.step alone would
    // land on the same limit again and repeat the same failed solve. Where the cut did not
    // halve the predictor's residual, that residual is no error of the step's size but a
    // contact that snaps under any step (one at its limit): cutting on cannot help. Nor where
    // the cut's solve got no nearer equilibrium than the one before (try_opening_step).
    const bool futile = (failed_start_residual_ > 0.0 && o.start_residual > 0.5 * failed_start_residual_) || no_nearer(o, failed_best_merit_);
    failed_start_residual_ = o.start_residual;
    failed_best_merit_ = o.best_merit;
    run_.path.step = futile ? 0.0 : 0.25 * h;  // 0: below min_step, on to opening control
    // Just after a relaxation jump Newton gets one try: where it failed it fails again.
    if (run_.path.after_relaxation) {
        ++run_.path.failed_tries;
        run_.path.mode = PathControl::relaxation;
        return false;
    }
    if (run_.path.step >= settings_.min_step) return false;
    run_.path.step = settings_.initial_step;
    run_.path.controlled = most_damaged_contact();
    if (run_.path.controlled < 0) {
        run_.path.mode = PathControl::relaxation;
        return false;
    }
    switch_to_opening();
    return false;
}

// Opening control of run_.path.controlled from here, unless it has been failing: past the
// hexagonal lattice's peak each switch to it cut three opening steps (four factorizations
// each) before the relaxation jump that followed all the same.
void ImplicitSolver::switch_to_opening() {
    run_.path.last_increment.clear();  // a displacement step's: it predicts no opening step
    if (skip_after_failures(run_.path.failed_openings, run_.path.openings_skipped)) {
        run_.path.mode = PathControl::relaxation;
        return;
    }
    run_.path.mode = PathControl::opening;
    run_.path.opening_step = settings_.opening_step * elastic_limit_strain() * state_.contacts.length[run_.path.controlled];
}

bool ImplicitSolver::try_opening_step(LoadStep& out) {
    const NewtonOutcome o = attempt_opening(run_.path.controlled, opening_of(run_.path.controlled) + sign_ * run_.path.opening_step);
    ++out.attempts;
    if (o.converged) {
        run_.path.failed_openings = 0;
        out.control = PathControl::opening;
        out.controlled_contact = run_.path.controlled;
        out.iterations = o.iterations;
        out.residual_ratio = o.residual_ratio;
        out.events = o.events;
        const double full = settings_.opening_step * elastic_limit_strain() * state_.contacts.length[run_.path.controlled];
        if (o.iterations <= 3) run_.path.opening_step = std::min(20.0 * full, 1.5 * run_.path.opening_step);
        // Back to driving the grip once the controlled contact carries nothing more.
        const ContactState& s = state_.contacts.state[run_.path.controlled];
        const double strength = sign_ > 0 ? tension_yield(params_, s.alpha_tension) : compression_yield(params_, s.alpha_compression);
        if (!is_bonded(s.mode) || strength == 0.0) run_.path.mode = PathControl::displacement;
        return true;
    }
    run_.path.opening_step *= 0.25;
    const double smallest = settings_.min_opening_step * elastic_limit_strain() * state_.contacts.length[run_.path.controlled];
    // A cut whose solve got no nearer equilibrium than the one before is Newton cycling on
    // something no step removes (a contact flipping between two branches of its law): on the
    // Kimachi Brazilian disk, opening steps cut from 0.05 to 8e-4 of the elastic opening each
    // cycled through the same merit of 32.2, six factorizations a solve. Stopping the cuts
    // there took the presets to their stop from 18.4 to 17.4 s.
    const bool futile = no_nearer(o, failed_opening_merit_);
    failed_opening_merit_ = o.best_merit;
    if (run_.path.opening_step < smallest || futile) {
        ++run_.path.failed_openings;
        run_.path.mode = PathControl::relaxation;
    }
    return false;
}

void ImplicitSolver::relaxation_step(LoadStep& out) {
    // Newton found no path here: the explicit solver carries the grip on by a step
    // and lets the specimen settle, the dynamics choosing the branch (the crack).
    const std::vector<double> x = state_.disks.x, y = state_.disks.y, theta = state_.disks.theta;
    const double lambda = run_.lambda;
    const std::int64_t softening = run_.softening_contacts;
    const std::uint64_t signature = softening_signature_;
    out.control = PathControl::relaxation;
    jump_from_peak(out);
    run_.path.after_relaxation = true;
    run_.path.step = settings_.initial_step;
    run_.path.mode = skip_after_failures(run_.path.failed_tries, run_.path.tries_skipped) ? PathControl::relaxation : PathControl::displacement;
    // Polish the relaxed state into an equilibrium at the held grip displacement, unless
    // contacts still compete (Newton would not settle that either) or polishing has been
    // failing: on the Kimachi Brazilian disk 22 of 26 polishes failed, in 171 iterations.
    bool settled = false;
    if (run_.softening_contacts <= 1 && !skip_after_failures(run_.path.failed_polishes, run_.path.polishes_skipped)) {
        const NewtonOutcome o = attempt_displacement(run_.lambda, false);
        out.iterations = o.iterations;
        settled = o.converged;
        run_.path.failed_polishes = settled ? 0 : run_.path.failed_polishes + 1;
    }
    run_.path.homogeneous_softening = settled && !out.events.broke() && softening > 1 ? signature : 0;
    out.residual_ratio = unbalanced_force_ratio(model_, state_);
    // The jump's own motion predicts the next displacement step (accept keeps it): after a
    // crack the affine field would stretch the fragments that the grip now carries rigidly.
    // On the Akiyoshi lattice past its peak that predictor left a first residual of a tenth of
    // the contact forces, and Newton failed after each jump; the jump's motion leaves 0.007.
    run_.path.last_increment = increment_from(x, y, theta, lambda);
}

// The jump's grip travel is run_.path.jump_fraction of the largest displacement step. A jump
// from the running peak that drops the force by over a tenth may have passed over higher
// equilibria within its travel: the hexagonal Kimachi lattice's jumps each raised the force
// 3.4 % until one collapsed the specimen, and the peak recorded was the equilibrium before,
// 1.6 % below the explicit one. Such a jump is redone from its start with half the travel
// while it drops, down to settings_.min_jump_fraction. A halved jump that ends above the
// start force is a new peak, taken (its travel kept for the jumps that follow). Otherwise
// the first jump stands, as if never halved: taking the halved one instead changed the
// chaotic post-peak paths of the Kimachi random packing (164 factorizations instead of 46)
// and of the Akiyoshi irregular compression, where nothing higher had been found.
void ImplicitSolver::jump_from_peak(LoadStep& out) {
    const double start_force = std::abs(run_.path.last_force);
    const bool past_peak = start_force < past_peak_fraction * run_.path.peak_force;
    const double tolerance = past_peak ? settings_.post_peak_relaxation_tolerance : settings_.relaxation_tolerance;
    const auto jump = [&](double fraction) {
        out.relaxation_steps += relax(out, sign_ * fraction * settings_.max_step * height_, tolerance);
        evaluate(false, Control{}, nullptr);
        return std::abs(grip_force());
    };
    const auto adopt = [&](const AssemblyState& state, double lambda, const StepReport& events) {
        state_ = state;
        run_.lambda = lambda;
        out.events = events;
        restart_from_assembly();
        evaluate(false, Control{}, nullptr);
    };
    const double first_fraction = run_.path.jump_fraction;
    const bool from_peak = run_.path.peak_force > 0.0 && start_force >= run_.path.peak_force && first_fraction > settings_.min_jump_fraction;
    const AssemblyState start = from_peak ? state_ : AssemblyState{};
    const double start_lambda = run_.lambda;
    const StepReport start_events = out.events;
    const double force = jump(first_fraction);
    if (force < start_force) run_.path.jump_fraction = 1.0;  // past the peak, unless a halved jump finds it on
    if (!from_peak || force >= drop_fraction * start_force) return;
    const AssemblyState first = state_;
    const double first_lambda = run_.lambda;
    const StepReport first_events = out.events;
    for (double fraction = 0.5 * first_fraction; fraction >= settings_.min_jump_fraction; fraction *= 0.5) {
        adopt(start, start_lambda, start_events);
        const double halved = jump(fraction);
        if (halved > start_force) {
            run_.path.jump_fraction = fraction;
            return;
        }
        if (halved >= drop_fraction * start_force) break;
    }
    adopt(first, first_lambda, first_events);
}

LoadStep ImplicitSolver::advance() {
    LoadStep out;
    failed_start_residual_ = 0.0;
    failed_best_merit_ = 0.0;
    failed_opening_merit_ = 0.0;
    for (bool accepted = false; !accepted;) {
        switch (run_.path.mode) {
            case PathControl::displacement: accepted = try_displacement_step(out); break;
            case PathControl::opening: accepted = try_opening_step(out); break;
            case PathControl::relaxation:
            case PathControl::dynamic:
                relaxation_step(out);
                accepted = true;
                break;
        }
    }
    accept(out);
    // Several contacts softening at once: the path branches (a homogeneous state that would
    // localize, contacts that compete). The static solution alone cannot tell which branch is
    // stable; the explicit solver carries the next step and its dynamics choose. Where the
    // last jump started from the same softening contacts and kept them whole, the dynamics
    // chose the homogeneous branch (a lattice row softening as one), and Newton follows it
    // until a contact breaks or another starts or stops softening: the Kimachi lattice's row
    // otherwise took 30 jumps, one after each displacement step, that broke nothing.
    const bool kept = out.control == PathControl::displacement && softening_signature_ == run_.path.homogeneous_softening && !out.events.broke();
    if (run_.softening_contacts > 1 && run_.path.mode != PathControl::opening && !settings_.homogeneous_post_peak && !kept) run_.path.mode = PathControl::relaxation;
    return out;
}

// The bookkeeping of an accepted step: its events, what the next step predicts from it, the
// new contacts it brings into reach; then it is the converged state. A displacement step that
// converged below anchor_residual_fraction of the force tolerance, or to the coordinates'
// round-off (what a correction reaches where the forces are small: the first steps of a large
// specimen, on 200,000 disks for its first 16 corrections), anchors the predictor.
void ImplicitSolver::accept(LoadStep& out) {
    constexpr double anchor_residual_fraction = 0.01;  // a corrected step's 1e-10 to 1e-9, not an uncorrected one's 1e-7
    // A Newton step's state is its solve's last iterate, already evaluated (its events in
    // out.events): evaluating it again was 45 % of the evaluations of an elastic run. A
    // relaxation jump's state is the explicit solver's.
    if (out.control == PathControl::relaxation) evaluate(false, Control{}, nullptr);
    run_.path.last_force = grip_force();
    run_.path.peak_force = std::max(run_.path.peak_force, std::abs(run_.path.last_force));
    const bool driven = out.control == PathControl::displacement;
    // Contacts already at their limit (closer than a smallest step) do not cut the next step.
    const double last = std::abs(run_.lambda - run_.converged.lambda) / height_;
    run_.path.limit_fraction = driven && last > 0.0 ? steps_to_next_limit(settings_.min_step / last) : 0.0;
    // The step's increment predicts the next step (a relaxation jump's is set by
    // relaxation_step; the switch from driving the grip to opening control clears it).
    if (driven || out.control == PathControl::opening)
        run_.path.last_increment = increment_from(run_.converged.disks.x, run_.converged.disks.y, run_.converged.disks.theta, run_.converged.lambda);
    else if (out.control != PathControl::relaxation)
        run_.path.last_increment.clear();
    if (driven) {
        if (run_.path.secant_open && run_.path.secant.size() == run_.path.last_increment.size())
            for (std::size_t u = 0; u < run_.path.secant.size(); ++u) run_.path.secant[u] += run_.path.last_increment[u];
        else
            run_.path.secant = run_.path.last_increment;
        run_.path.secant_open = !(out.residual_ratio <= std::max(anchor_residual_fraction * settings_.force_tolerance, roundoff_force_ / force_scale_));
        if (!run_.path.secant_open) {
            run_.path.earlier_chord.swap(run_.path.chord);
            run_.path.chord = run_.path.secant;
        }
    } else {
        run_.path.secant.clear();
        run_.path.secant_open = false;
        run_.path.chord.clear();
        run_.path.earlier_chord.clear();
    }
    if (add_contacts_in_reach(&out.events.new_contacts)) evaluate(false, Control{}, nullptr);
    // A chord across a break, a contact softened to zero, re-closed or made is no sample of
    // one smooth path: the quadratic waits for three anchors after it.
    const StepReport& e = out.events;
    if (e.broke() || e.softened > 0 || e.reclosed > 0 || e.new_contacts > 0) {
        run_.path.chord.clear();
        run_.path.earlier_chord.clear();
    }
    save_converged();
}

// The unknowns' change from the given positions and grip displacement to the current ones.
std::vector<double> ImplicitSolver::increment_from(const std::vector<double>& x, const std::vector<double>& y,
                                                   const std::vector<double>& theta, double lambda) const {
    std::vector<double> increment(unknowns_, 0.0);
    const DiskMotion& d = state_.disks;
    const std::vector<double>* now[disk_dofs] = {&d.x, &d.y, &d.theta};
    const std::vector<double>* before[disk_dofs] = {&x, &y, &theta};
    for (std::size_t k = 0; k < d.size(); ++k)
        for (int q = 0; q < disk_dofs; ++q)
            if (const std::int32_t u = unknown_[disk_dofs * k + q]; u >= 0) increment[u] = (*now[q])[k] - (*before[q])[k];
    increment.back() = run_.lambda - lambda;
    return increment;
}

// A search once some disk has moved a margin since the last: Newton calls it on every
// iterate, since one load step can carry a disk (a loose fragment most of all) across
// several margins, past a neighbour or into a platen unseen; a search only at the step's end
// found such contacts deep in overlap (a 4.3 MPa spike on a 1.1 MPa Brazilian curve).
// A contact found mid-step is dated back to the step's start, where its law's step begins
// (evaluate steps every contact from the converged state): made at the iterate instead, its
// overlap there would carry no force and the whole step's slip would count as its own.
bool ImplicitSolver::add_contacts_in_reach(std::int32_t* new_disk_contacts) {
    if (largest_move(run_.search, state_) <= run_.search.margin) return false;
    Contacts& c = state_.contacts;
    WallContacts& w = state_.wall_contacts;
    const std::size_t contacts_before = c.size(), walls_before = w.size();
    const std::int32_t added = search_contacts(run_.search, model_, state_, adjacency_);
    if (new_disk_contacts) *new_disk_contacts += added;
    if (added > 0) adjacency_.build(model_.disks.size(), c);
    if (law_.kind == LawKind::parallel_bond) make_bond_sections(law_, model_, c, sections_, contacts_before);
    for (std::size_t k = contacts_before; k < c.size(); ++k) {
        c.set_rest(k, model_.disks, run_.converged.disks.x, run_.converged.disks.y);
        run_.converged.contacts.push_back(c.state[k]);
        if (law_.kind == LawKind::parallel_bond) run_.converged.bonds.push_back(c.bond_state[k]);
    }
    for (std::size_t k = walls_before; k < w.size(); ++k) {
        w.set_rest(k, model_.disks, run_.converged.disks.y, run_.converged.wall_y[w.wall[k]], model_.walls[w.wall[k]].facing);
        run_.converged.walls.push_back(w.state[k]);
    }
    return c.size() > contacts_before || w.size() > walls_before;
}

// A relaxation jump's explicit run (ImplicitSolver::relax) in its stages: the grip's travel
// planned in whole steps of the explicit solver, each step driving or holding the grip, the
// time step taken anew where contacts are made, and the tests that end the jump (balanced,
// stalled, collapsed, non-finite).
struct ImplicitSolver::Relaxation {
    // A jump whose grip force falls below this fraction of its start is a collapse: nothing
    // carries the grip any more, and the fragments' motion on is no quasi-static state. Run
    // on, the Akiyoshi irregular compression's crushed bonds (compressive strength softened
    // to zero) let disks pass through each other until two centres met (0.08 % of the force
    // was left 90 steps before) and the run went non-finite.
    static constexpr double collapse_fraction = 0.01;

    Relaxation(ImplicitSolver& solver, const ExplicitSettings& dynamic, double grip_step, double tolerance)
        : s(solver), dynamics(s.model_, s.state_, run, s.law_, dynamic), grip_step(grip_step), tolerance(tolerance),
          // The grip moves on by `grip_step` at the test's strain rate, then is held.
          speed(s.sign_ * s.settings_.relaxation_strain_rate * s.height_) {
        plan_grip();
        // From the affine velocity field of the grip's motion, as the explicit test starts:
        // from rest, the grip would first stretch the contacts next to it alone.
        const DiskModel& md = s.model_.disks;
        DiskMotion& d = s.state_.disks;
        for (std::size_t k = 0; k < d.size(); ++k)
            if (md.role[k] == DiskRole::free) d.vy[k] = velocity * s.affine_[k];
        timed_contacts = s.state_.contacts.size();
        start_force = std::abs(s.grip_force());
    }

    // The rest of the grip's travel in whole steps of the solver's.
    void plan_grip() {
        const double rest = grip_step - travelled;
        const std::int64_t left = std::int64_t(std::ceil(std::abs(rest) / (std::abs(speed) * dynamics.time_step())));
        moving = steps + left;
        velocity = left > 0 ? rest / (double(left) * dynamics.time_step()) : 0.0;
    }

    // One explicit step; false once the jump ends.
    bool step(LoadStep& load_step) {
        DiskMotion& d = s.state_.disks;
        const bool driving = steps < moving;
        if (steps == moving) {
            // The grip stops: so does everything (kinetic damping), and the held specimen
            // settles from rest near its equilibrium instead of ringing.
            d.stop();
        }
        const StepReport r = dynamics.step(driving ? velocity : 0.0, 0.0);
        if (driving) {
            s.run_.lambda += velocity * dynamics.time_step();
            travelled += velocity * dynamics.time_step();
        }
        ++steps;
        load_step.events.then(r);
        // Contacts made during the jump (a specimen collapsing) stiffen it: 97 new ones
        // among the Akiyoshi packing's 2,428 cut its critical step by 21 %, past the step's
        // 10 % margin, and the jump went non-finite.
        if (steps % 50 == 0 && s.state_.contacts.size() != timed_contacts) {
            timed_contacts = s.state_.contacts.size();
            dynamics.update_time_step();
            if (steps < moving) plan_grip();
        }
        if (steps % 50 == 0 && std::abs(s.grip_force()) < collapse_fraction * start_force) return false;
        // The held specimen's balance is checked from 50 steps on: the jump ends at
        // equilibrium, whenever that comes (a wait of 200 was a quarter of the Kimachi
        // lattice's relaxation steps; its post-peak curve the same to 7 digits without).
        if (steps % 50 == 0 && steps >= moving + 50 && balanced_or_stalled()) return false;
        return !(steps % 1000 == 0 && first_non_finite_disk(d) >= 0);
    }

    bool balanced_or_stalled() {
        const double ratio = unbalanced_force_ratio(s.model_, s.state_);
        if (ratio < tolerance) return true;
        // A specimen that does not settle (fragments sliding on after a collapse) ends the
        // jump once its ratio has not halved over the last 5,000 steps: running on to
        // relaxation_max_steps cost up to ten times the whole explicit test.
        if (steps % 1000 == 0) {
            if (ratios.size() == 5 && ratio > 0.5 * ratios.front()) return true;
            if (ratios.size() == 5) ratios.erase(ratios.begin());
            ratios.push_back(ratio);
        }
        return false;
    }

    ImplicitSolver& s;
    ExplicitState run;  // the jump's own: its time step and search, from its start
    ExplicitSolver dynamics;
    const double grip_step, tolerance, speed;
    std::int64_t steps = 0, moving = 0;  // steps so far; the step at which the grip stops
    double velocity = 0.0, travelled = 0.0;
    std::vector<double> ratios;  // the unbalanced-force ratio every 1,000 steps, the last five
    std::size_t timed_contacts = 0;
    double start_force = 0.0;
};

std::int64_t ImplicitSolver::relax(LoadStep& step, double grip_step, double tolerance) {
    // Explicit steps from rest with the grips (or platens) held, until the unbalanced forces
    // have died out: the jump across a snap-back to the next equilibrium.
    ExplicitSettings dynamic = settings_.relaxation;
    dynamic.threads = settings_.threads;
    dynamic.lateral_grips_fixed = settings_.lateral_grips_fixed;
    dynamic.wall_friction = settings_.wall_friction;
    state_.disks.stop();
    std::int64_t steps = 0;
    {
        Relaxation jump(*this, dynamic, grip_step, tolerance);
        while (jump.steps < settings_.relaxation_max_steps && jump.step(step)) {
        }
        steps = jump.steps;
        if (steps >= settings_.relaxation_max_steps) ++step.capped_relaxations;
    }
    state_.disks.stop();  // the statics go on from rest
    // The explicit solver may have added contacts: start the bookkeeping afresh from here.
    restart_from_assembly();
    return steps;
}

// The assembly as it is now (after explicit steps, which may have added contacts, or put back
// from a copy) becomes the converged state, with the contact search and adjacency made afresh.
void ImplicitSolver::restart_from_assembly() {
    run_.search = start_search(model_, state_);
    make_sections();  // the contacts may be others from the first made since
    adjacency_.build(model_.disks.size(), state_.contacts);
    save_converged();
}

}  // namespace rockdem::sim
