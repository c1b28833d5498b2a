// The implicit solver's Newton iteration with backtracking line search, its predictor, and
// the solves under displacement and opening control (implicit_solver.h).
#include "sim/model/contact_geometry.h"
#include "sim/solvers/implicit/implicit_solver_linear.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rockdem::sim {

// One Newton solve (ImplicitSolver::newton) in its stages: the convergence test; a correction,
// first on the last factorization (stale) and else on this iterate's Jacobian (fresh: GMRES on
// that factorization or a new one, then the backtracking line search); and the bookkeeping of
// progress by which a solve that cycles or converges only linearly is given up.
struct ImplicitSolver::NewtonRun {
    // Newton that has not improved on its best merit for this many iterations is cycling
    // (a contact snapping back and forth between two states): the solve has failed.
    static constexpr int stagnation_limit = 3;
    static constexpr double stale_contraction = 0.1;
    // GMRES on a stale factorization gets at most 30 iterations a solve (and the rest of what a
    // factorization costs, Linear::krylov_solve), and must solve accurately enough for
    // Newton's energy test (1e-9 of the first correction's work): to 1e-10 of the residual. At
    // 1e-8 the irregular packings' Newton took more iterations and fell back to factorizations
    // (186 instead of 27 on the Kimachi random packing). A fresh factorization's solve is
    // refined to the same tolerance.
    static constexpr int krylov_iterations = 30;
    static constexpr double krylov_tolerance = 1e-10;
    // Corrections that each fail to halve the merit are linear convergence: the Jacobian no
    // longer describes the residual (a contact cycling between branches of its law), or the
    // line search halves every correction short of a contact that would snap (the merit then
    // halves exactly, iteration after iteration: measured on the hexagonal Kimachi lattice, 18
    // iterations before the snap, and the solve failed all the same). At such rates (0.88 per
    // iteration measured on the Kimachi Brazilian test) the budget of iterations runs out
    // before the tolerance, so the solve is given up after this many in a row instead of at
    // max_iterations. Counting only the corrections without a cut, and three in a row, the
    // presets to their stop took 26.2 s implicit; counting all, four in a row, 21.8 s (three:
    // 22.0 s, and the hexagonal peak 1.6 % low).
    static constexpr int slow_limit = 4;
    static constexpr double slow_contraction = 0.45;

    NewtonRun(ImplicitSolver& solver, const Control& control, StepReport& events)
        : s(solver), control(control), events(events),
          // The opening constraint is met once within 1e-9 of the contact's elastic-limit opening.
          constraint_tolerance(control.opening ? 1e-9 * s.params_.tension_strength / s.params_.normal_modulus *
                                                     s.state_.contacts.length[control.contact]
                                               : 0.0),
          step_motion(std::abs(control.target - (control.opening ? s.opening_of(control.contact) : s.run_.converged.lambda))),
          stiffness(s.modulus_ * s.model_.thickness) {
        norm = evaluate_iterate(false);
        out.start_residual = norm;
    }

    // The contacts' local stiffnesses are computed only where a Jacobian is assembled from them
    // (a fresh solve): the stale solves and the line search's trials need the residual alone.
    double evaluate_iterate(bool tangent) {
        tangent_here = tangent;
        return s.evaluate(tangent, control, &events);
    }
    // The line search's merit √(‖r‖² + (k c)²), k = E t (the contacts' modulus) turning the control's misfit into a force.
    double merit(double force_norm) const { return std::hypot(force_norm, stiffness * s.residual_[s.unknowns_ - 1]); }

    enum class Verdict { converged, failed, going_on };
    Verdict test() {
        // N: the coordinates' round-off; a hair for a specimen without contacts.
        const double floor = std::max(1e-14 * s.modulus_ * s.model_.thickness * 1e-6, s.roundoff_force_);
        const bool forces = norm <= s.settings_.force_tolerance * s.force_scale_ + floor;
        const bool path = std::abs(s.residual_[s.unknowns_ - 1]) <= constraint_tolerance;
        // The work is measured against the larger of the first correction's and the contact
        // forces' work over the step's motion: a predictor that was nearly exact leaves a
        // first work at round-off, which no later iteration could undercut.
        const double reference = std::max(first_work, s.force_scale_ * step_motion);
        const bool energy = first_work <= 0.0 || work <= s.settings_.energy_tolerance * reference;
        out.residual_ratio = s.force_scale_ > 0.0 ? norm / s.force_scale_ : 0.0;
        if (!std::isfinite(norm)) return Verdict::failed;
        if (forces && path && energy) {
            out.converged = true;
            out.unstable = events.unstable;
            out.events = events;
            return Verdict::converged;
        }
        if (out.iterations >= s.settings_.max_iterations || since_best >= stagnation_limit || slow >= slow_limit) return Verdict::failed;
        return Verdict::going_on;
    }

    // One correction from the current iterate; false where a factorization failed.
    bool correct() {
        ++out.iterations;
        const Eigen::Map<const Eigen::VectorXd> r(s.residual_.data(), s.unknowns_);
        rhs = -r;
        base = s.iterate();
        merit_before = merit(norm);
        scale = 1.0;
        trial = 0.0;
        // With a multigrid hierarchy the solves are iterative, and need to leave no less than
        // the residual at which a step anchors the predictor's secant (accept), a tenth of it:
        // about 1e-3 of the right-hand side's norm where a step needs its one correction.
        multigrid_tolerance =
            std::clamp(1e-3 * s.settings_.force_tolerance * s.force_scale_ / std::max(rhs.norm(), 1e-300), krylov_tolerance, 1e-2);
        // Modified Newton: the last factorization (an earlier iterate's or step's, with this
        // control) serves while it cuts the merit tenfold per iteration; else this iterate's
        // Jacobian is factored. In the elastic range and along smooth yielding one
        // factorization then carries many steps.
        if (s.linear_->factored_for(s.unknowns_, control.opening, control.contact) && stale_correction()) {
            slow = 0;
            return true;
        }
        return fresh_correction();
    }

    // The correction on the last factorization, kept where it cuts the merit tenfold; else the
    // iterate is put back and evaluated with its tangent for a fresh correction.
    bool stale_correction() {
        solved = s.linear_->stale_solve(rhs, multigrid_tolerance);
        scale = s.correction_scale(solved.data());
        s.set_iterate(base, std::vector<double>(solved.data(), solved.data() + s.unknowns_), scale);
        trial = evaluate_iterate(false);
        if (merit(trial) <= stale_contraction * merit_before) return true;
        s.set_iterate(base, std::vector<double>(s.unknowns_, 0.0), 0.0);
        norm = evaluate_iterate(true);
        scale = 1.0;
        return false;
    }

    // This iterate's Jacobian, solved by GMRES on the last factorization where that converges
    // within krylov_iterations, else factored; then the line search along the correction.
    bool fresh_correction() {
        if (!tangent_here) norm = evaluate_iterate(true);
        s.assemble_jacobian(control);
        Linear& linear = *s.linear_;
        // On an LU, GMRES takes about two iterations more than the contacts whose tangent
        // changed since it was factored (the hexagonal Kimachi lattice: 1 changed, 3.1 on
        // average; 3, 5.4; 5, 7.2; 9, 12); over 20 changed, 33 of 39 solves failed after 25
        // iterations on average, each followed by the factorization all the same. The
        // multigrid's GMRES iterates on the whole operator, whatever changed.
        const std::int64_t expected = linear.multigrid ? 0 : s.changed_tangents() + 2;
        const bool krylov = linear.factored_unknowns == s.unknowns_ &&
                            linear.krylov_solve(rhs, solved, krylov_iterations, linear.multigrid ? multigrid_tolerance : krylov_tolerance, expected);
        if (!krylov) {
            const std::int64_t lu_before = linear.lu_factorizations, hierarchies_before = linear.hierarchies;
            const bool factored = linear.factorize(s.unknowns_, control.opening, control.contact, s.multigrid_applies(control));
            if (factored) solved = linear.refined_solve(rhs, linear.multigrid ? multigrid_tolerance : krylov_tolerance);
            s.run_.factorizations += linear.lu_factorizations - lu_before;  // the refined solve may fall back to an LU
            s.run_.multigrid_builds += linear.hierarchies - hierarchies_before;
            if (!factored) return false;
            s.factored_tangents_ = s.tangents_;
        }
        line_search();
        slow = merit(trial) > slow_contraction * merit_before ? slow + 1 : 0;
        return true;
    }

    // Backtracking: the correction halved until the merit falls (at most four times).
    void line_search() {
        const std::vector<double> correction(solved.data(), solved.data() + s.unknowns_);
        scale = s.correction_scale(solved.data());
        s.set_iterate(base, correction, scale);
        trial = evaluate_iterate(false);
        for (int cuts = 0; s.settings_.line_search && cuts < 4 && !(merit(trial) < merit_before); ++cuts) {
            scale *= 0.5;
            s.set_iterate(base, correction, scale);
            trial = evaluate_iterate(false);
        }
    }

    // After a correction: the merit's best so far, and the work for the energy test.
    void record_progress() {
        const auto force_work = [&](const Eigen::VectorXd& forces) {
            return std::abs(solved.head(s.unknowns_ - 1).dot(forces.head(s.unknowns_ - 1)));
        };
        if (first_work <= 0.0) first_work = force_work(rhs);
        norm = trial;
        if (merit(trial) < best_merit) {
            best_merit = merit(trial);
            out.best_merit = best_merit;
            since_best = 0;
        } else {
            ++since_best;
        }
        work = scale * force_work(Eigen::Map<const Eigen::VectorXd>(s.residual_.data(), s.unknowns_));
        if (first_work <= 0.0) first_work = work;  // opening control: the step's load comes with the first correction
    }

    ImplicitSolver& s;
    const Control& control;
    StepReport& events;
    const double constraint_tolerance, step_motion, stiffness;
    NewtonOutcome out;
    bool tangent_here = false;  // whether the last evaluation, at the current iterate, computed the tangents
    double norm = 0.0, first_work = -1.0, work = 0.0;
    double best_merit = std::numeric_limits<double>::infinity();
    int since_best = 0, slow = 0;
    // The correction under way.
    Eigen::VectorXd rhs, solved;
    std::vector<double> base;
    double merit_before = 0.0, scale = 1.0, trial = 0.0, multigrid_tolerance = 0.0;
};

NewtonOutcome ImplicitSolver::newton(const Control& control, StepReport& events) {
    NewtonRun run(*this, control, events);
    for (;;) {
        if (add_contacts_in_reach()) run.norm = run.evaluate_iterate(false);
        if (run.test() != NewtonRun::Verdict::going_on || !run.correct()) return run.out;
        run.record_progress();
    }
}

// A Newton correction that would move a disk by more than a tenth of the smallest radius is
// scaled down to that: a full correction that large leaps to a distant root of the discrete
// equations (disks driven through each other, forces 1e9 times the step's), where the
// relative force criterion is met all the same. Legitimate corrections of a load step are
// thousands of times smaller.
double ImplicitSolver::correction_scale(const double* correction) const {
    double largest = 0.0;
    for (std::int32_t u = 0; u < unknowns_; ++u)
        if (translation_[u]) largest = std::max(largest, std::abs(correction[u]));
    return largest > largest_move_ ? largest_move_ / largest : 1.0;
}

// The first iterate of a displacement step. Where `curved` and the last three anchors span
// a smooth stretch of the path (chords of the same sense, and the quadratic's bend under a
// hundredth of its linear part), the quadratic through them, extrapolated to this step's grip
// displacement: on the elastic Tako packing the secant's error grew by 2.5e-8 of the forces a
// step (the geometric non-linearity) and 20 of 102 steps were corrected; with the quadratic,
// 8; along the Akiyoshi irregular compression's yielding the factorizations fell from 691
// to 53. Else the secant from the last anchor (or the last step's increment) scaled to this
// step (exact in the elastic range, geometry aside), or else the affine field of the grip's
// motion. A predictor that moved the grip alone would put the whole step into the contacts
// next to it, and the law could snap them before Newton has spread the strain.
std::vector<double> ImplicitSolver::predictor(double grip_step, bool curved) const {
    const std::int32_t lambda = unknowns_ - 1;
    if (!run_.path.secant.empty() && sign_ * run_.path.secant.back() > 0.0) {
        if (curved && run_.path.chord.size() == std::size_t(unknowns_) && run_.path.earlier_chord.size() == std::size_t(unknowns_) &&
            sign_ * run_.path.chord.back() > 0.0 && sign_ * run_.path.earlier_chord.back() > 0.0) {
            // Newton's divided differences on the anchors' λ: the last anchor at t = 0, the one
            // before at −h1, the one before that at −(h1 + h0); now at t = since.
            const double h1 = run_.path.chord.back(), h0 = run_.path.earlier_chord.back();
            const double since = run_.path.secant_open ? run_.path.secant.back() : 0.0, t = since + grip_step;
            std::vector<double> move(unknowns_);
            double linear_part = 0.0, bend_part = 0.0;
            for (std::int32_t u = 0; u < lambda; ++u) {
                const double slope = run_.path.chord[u] / h1, bend = (slope - run_.path.earlier_chord[u] / h0) / (h1 + h0);
                linear_part = std::max(linear_part, std::abs(slope * t));
                bend_part = std::max(bend_part, std::abs(bend * t * (t + h1)));
                move[u] = slope * t + bend * t * (t + h1) - (run_.path.secant_open ? run_.path.secant[u] : 0.0);
            }
            move[lambda] = grip_step;
            // At most four of the anchors' spans ahead: each chord is a difference of
            // coordinates good to ε |x|, and that error in the bend grows with the square of
            // the reach (the Kimachi lattice, extrapolated 80 spans from its first small steps,
            // left 1e-7 of the forces where the secant is exact).
            constexpr double reach = 4.0;
            if (bend_part <= 0.01 * linear_part && std::abs(t) <= reach * std::abs(h1 + h0)) return move;
        }
        return scaled(run_.path.secant, grip_step / run_.path.secant.back());
    }
    const double last = run_.path.last_increment.empty() ? 0.0 : run_.path.last_increment.back();
    // An opening step that carried the grip back (across a snap-back) is no response to it.
    if (sign_ * last > 0.0) return scaled(run_.path.last_increment, grip_step / last);
    std::vector<double> move(unknowns_, 0.0);
    const DiskMotion& d = state_.disks;
    for (std::size_t k = 0; k < d.size(); ++k) {
        const std::int32_t u = unknown_[disk_dofs * k + 1];
        if (u >= 0 && u != lambda) move[u] = grip_step * affine_[k];
    }
    move[lambda] = grip_step;
    return move;
}

NewtonOutcome ImplicitSolver::solve_displacement(double displacement) {
    const NewtonOutcome out = attempt_displacement(displacement, false);
    if (out.converged) {
        LoadStep step;
        step.residual_ratio = out.residual_ratio;
        step.events = out.events;
        accept(step);
    }
    return out;
}

NewtonOutcome ImplicitSolver::attempt_displacement(double displacement, bool curved) {
    Control control;
    control.target = displacement;
    set_iterate(iterate(), predictor(displacement - run_.lambda, curved), 1.0);
    StepReport events;
    const NewtonOutcome out = newton(control, events);
    if (!out.converged) restore_converged();
    return out;
}

// The first iterate of an opening step: the last opening step's increment, scaled by this
// step's change of the controlled contact's opening over that step's (linearized), as the
// displacement predictor scales by the grip's; no move where there is none. Without it the
// Akiyoshi irregular compression's 172 opening steps took 711 iterations.
std::vector<double> ImplicitSolver::opening_predictor(std::int32_t contact, double opening) const {
    if (run_.path.last_increment.empty()) return std::vector<double>(unknowns_, 0.0);
    const Contacts& c = state_.contacts;
    const std::int32_t i = c.i[contact], j = c.j[contact];
    const PairFrame frame = pair_frame(state_.disks, i, j);
    const auto change = [&](std::int32_t disk, int q) {
        const std::int32_t u = unknown_[disk_dofs * disk + q];
        return u >= 0 ? run_.path.last_increment[u] : 0.0;
    };
    const double last = frame.nx * (change(j, 0) - change(i, 0)) + frame.ny * (change(j, 1) - change(i, 1));
    if (last == 0.0) return std::vector<double>(unknowns_, 0.0);
    return scaled(run_.path.last_increment, (opening - opening_of(contact)) / last);
}

std::vector<double> ImplicitSolver::scaled(const std::vector<double>& increment, double factor) const {
    std::vector<double> move(unknowns_);
    for (std::int32_t u = 0; u < unknowns_; ++u) move[u] = increment[u] * factor;
    return move;
}

NewtonOutcome ImplicitSolver::attempt_opening(std::int32_t contact, double opening) {
    set_iterate(iterate(), opening_predictor(contact, opening), 1.0);
    Control control;
    control.opening = true;
    control.contact = contact;
    control.target = opening;
    StepReport events;
    const NewtonOutcome out = newton(control, events);
    if (!out.converged) restore_converged();
    return out;
}

}  // namespace rockdem::sim
