// The implicit solver's Newton iteration with backtracking line search, its predictor, and
// the solves under displacement and opening control (implicit_solver.h).
#include "sim/model/contact_geometry.h"
#include "sim/solvers/implicit/implicit_solver_linear.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rockdem::sim {

NewtonOutcome ImplicitSolver::newton(const Control& control, StepReport& events) {
    NewtonOutcome out;
    // The opening constraint is met once within 1e-9 of the contact's elastic-limit opening.
    const double constraint_tolerance = control.opening
        ? 1e-9 * params_.tension_strength / params_.normal_modulus * a_.contacts.length[control.contact]
        : 0.0;
    const double step_motion = std::abs(control.target - (control.opening ? opening_of(control.contact) : converged_.lambda));
    // The contacts' local stiffnesses are computed only where a Jacobian is assembled from them
    // (a fresh solve): the stale solves and the line search's trials need the residual alone.
    bool tangent_here = false;  // whether the last evaluation, at the current iterate, computed them
    const auto evaluate_iterate = [&](bool tangent) {
        tangent_here = tangent;
        return evaluate(tangent, control, &events);
    };
    double norm = evaluate_iterate(false);
    out.start_residual = norm;
    double first_work = -1.0, work = 0.0;
    // Newton that has not improved on its best merit for this many iterations is cycling
    // (a contact snapping back and forth between two states): the solve has failed.
    constexpr int stagnation_limit = 3;
    constexpr double stale_contraction = 0.1;
    // GMRES on a stale factorization gets at most 30 iterations a solve (and the rest of what a
    // factorization costs, Linear::krylov_solve), and must solve accurately enough for
    // Newton's energy test (1e-9 of the first correction's work): to 1e-10 of the residual. At
    // 1e-8 the irregular packings' Newton took more iterations and fell back to factorizations
    // (186 instead of 27 on the Kimachi random packing). A fresh factorization's solve is
    // refined to the same tolerance.
    constexpr int krylov_iterations = 30;
    constexpr double krylov_tolerance = 1e-10;
    double best_merit = std::numeric_limits<double>::infinity();
    int since_best = 0;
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
    constexpr int slow_limit = 4;
    constexpr double slow_contraction = 0.45;
    int slow = 0;
    for (;;) {
        if (add_contacts_in_reach()) norm = evaluate_iterate(false);
        // N: the coordinates' round-off; a hair for a specimen without contacts.
        const double floor = std::max(1e-14 * params_.normal_modulus * a_.thickness * 1e-6, roundoff_force_);
        const bool forces = norm <= settings_.force_tolerance * force_scale_ + floor;
        const bool path = std::abs(residual_[unknowns_ - 1]) <= constraint_tolerance;
        // The work is measured against the larger of the first correction's and the contact
        // forces' work over the step's motion: a predictor that was nearly exact leaves a
        // first work at round-off, which no later iteration could undercut.
        const double reference = std::max(first_work, force_scale_ * step_motion);
        const bool energy = first_work <= 0.0 || work <= settings_.energy_tolerance * reference;
        out.residual_ratio = force_scale_ > 0.0 ? norm / force_scale_ : 0.0;
        if (!std::isfinite(norm)) return out;
        if (forces && path && energy) {
            out.converged = true;
            out.unstable = events.unstable;
            out.events = events;
            return out;
        }
        if (out.iterations >= settings_.max_iterations || since_best >= stagnation_limit || slow >= slow_limit) return out;
        ++out.iterations;
        const Eigen::Map<const Eigen::VectorXd> r(residual_.data(), unknowns_);
        const Eigen::VectorXd rhs = -r;
        const std::vector<double> base = iterate();
        // Backtracking line search on the merit √(‖r‖² + (k c)²), k = E_n t turning the
        // control's misfit into a force: halve the correction until the merit falls.
        const double stiffness = params_.normal_modulus * a_.thickness;
        const auto merit = [&](double force_norm) { return std::hypot(force_norm, stiffness * residual_[unknowns_ - 1]); };
        const double merit_before = merit(norm);
        Eigen::VectorXd solved;
        double scale = 1.0, trial = 0.0;
        // Modified Newton: the last factorization (an earlier iterate's or step's, with this
        // control) serves while it cuts the merit tenfold per iteration; else this iterate's
        // Jacobian is factored. In the elastic range and along smooth yielding one
        // factorization then carries many steps.
        bool fresh = !linear_->factored_for(unknowns_, control.opening, control.contact);
        // With a multigrid hierarchy the solves are iterative, and need to leave no less than
        // the residual at which a step anchors the predictor's secant (accept), a tenth of it:
        // about 1e-3 of the right-hand side's norm where a step needs its one correction.
        const double multigrid_tolerance =
            std::clamp(1e-3 * settings_.force_tolerance * force_scale_ / std::max(rhs.norm(), 1e-300), krylov_tolerance, 1e-2);
        if (!fresh) {
            solved = linear_->stale_solve(rhs, multigrid_tolerance);
            scale = correction_scale(solved.data());
            set_iterate(base, std::vector<double>(solved.data(), solved.data() + unknowns_), scale);
            trial = evaluate_iterate(false);
            if (!(merit(trial) <= stale_contraction * merit_before)) {
                set_iterate(base, std::vector<double>(unknowns_, 0.0), 0.0);
                norm = evaluate_iterate(true);
                fresh = true;
                scale = 1.0;
            }
        }
        if (fresh) {
            // This iterate's Jacobian, solved by GMRES on the last factorization where that
            // converges within krylov_iterations, else factored.
            if (!tangent_here) norm = evaluate_iterate(true);
            assemble_jacobian(control);
            // On an LU, GMRES takes about two iterations more than the contacts whose tangent
            // changed since it was factored (the hexagonal Kimachi lattice: 1 changed, 3.1 on
            // average; 3, 5.4; 5, 7.2; 9, 12); over 20 changed, 33 of 39 solves failed after 25
            // iterations on average, each followed by the factorization all the same. The
            // multigrid's GMRES iterates on the whole operator, whatever changed.
            const std::int64_t expected = linear_->multigrid ? 0 : changed_tangents() + 2;
            const bool krylov = linear_->factored_unknowns == unknowns_ &&
                                linear_->krylov_solve(rhs, solved, krylov_iterations, linear_->multigrid ? multigrid_tolerance : krylov_tolerance, expected);
            if (!krylov) {
                const std::int64_t lu_before = linear_->lu_factorizations, hierarchies_before = linear_->hierarchies;
                const bool factored = linear_->factorize(unknowns_, control.opening, control.contact, multigrid_applies(control));
                if (factored) solved = linear_->refined_solve(rhs, linear_->multigrid ? multigrid_tolerance : krylov_tolerance);
                factorizations_ += linear_->lu_factorizations - lu_before;  // the refined solve may fall back to an LU
                multigrid_builds_ += linear_->hierarchies - hierarchies_before;
                if (!factored) return out;
                factored_tangents_ = tangents_;
            }
            const std::vector<double> correction(solved.data(), solved.data() + unknowns_);
            scale = correction_scale(solved.data());
            set_iterate(base, correction, scale);
            trial = evaluate_iterate(false);
            int cuts = 0;
            for (; settings_.line_search && cuts < 4 && !(merit(trial) < merit_before); ++cuts) {
                scale *= 0.5;
                set_iterate(base, correction, scale);
                trial = evaluate_iterate(false);
            }
            slow = merit(trial) > slow_contraction * merit_before ? slow + 1 : 0;
        } else {
            slow = 0;
        }
        const auto force_work = [&](const Eigen::VectorXd& forces) {
            return std::abs(solved.head(unknowns_ - 1).dot(forces.head(unknowns_ - 1)));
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
        work = scale * force_work(Eigen::Map<const Eigen::VectorXd>(residual_.data(), unknowns_));
        if (first_work <= 0.0) first_work = work;  // opening control: the step's load comes with the first correction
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
    if (!path_.secant.empty() && sign_ * path_.secant.back() > 0.0) {
        if (curved && path_.chord.size() == std::size_t(unknowns_) && path_.earlier_chord.size() == std::size_t(unknowns_) &&
            sign_ * path_.chord.back() > 0.0 && sign_ * path_.earlier_chord.back() > 0.0) {
            // Newton's divided differences on the anchors' λ: the last anchor at t = 0, the one
            // before at −h1, the one before that at −(h1 + h0); now at t = since.
            const double h1 = path_.chord.back(), h0 = path_.earlier_chord.back();
            const double since = path_.secant_open ? path_.secant.back() : 0.0, t = since + grip_step;
            std::vector<double> move(unknowns_);
            double linear_part = 0.0, bend_part = 0.0;
            for (std::int32_t u = 0; u < lambda; ++u) {
                const double slope = path_.chord[u] / h1, bend = (slope - path_.earlier_chord[u] / h0) / (h1 + h0);
                linear_part = std::max(linear_part, std::abs(slope * t));
                bend_part = std::max(bend_part, std::abs(bend * t * (t + h1)));
                move[u] = slope * t + bend * t * (t + h1) - (path_.secant_open ? path_.secant[u] : 0.0);
            }
            move[lambda] = grip_step;
            // At most four of the anchors' spans ahead: each chord is a difference of
            // coordinates good to ε |x|, and that error in the bend grows with the square of
            // the reach (the Kimachi lattice, extrapolated 80 spans from its first small steps,
            // left 1e-7 of the forces where the secant is exact).
            constexpr double reach = 4.0;
            if (bend_part <= 0.01 * linear_part && std::abs(t) <= reach * std::abs(h1 + h0)) return move;
        }
        return scaled(path_.secant, grip_step / path_.secant.back());
    }
    const double last = path_.last_increment.empty() ? 0.0 : path_.last_increment.back();
    // An opening step that carried the grip back (across a snap-back) is no response to it.
    if (sign_ * last > 0.0) return scaled(path_.last_increment, grip_step / last);
    std::vector<double> move(unknowns_, 0.0);
    const Disks& d = a_.disks;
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
    set_iterate(iterate(), predictor(displacement - lambda_, curved), 1.0);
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
    if (path_.last_increment.empty()) return std::vector<double>(unknowns_, 0.0);
    const Contacts& c = a_.contacts;
    const std::int32_t i = c.i[contact], j = c.j[contact];
    const PairFrame frame = pair_frame(a_.disks, i, j);
    const auto change = [&](std::int32_t disk, int q) {
        const std::int32_t u = unknown_[disk_dofs * disk + q];
        return u >= 0 ? path_.last_increment[u] : 0.0;
    };
    const double last = frame.nx * (change(j, 0) - change(i, 0)) + frame.ny * (change(j, 1) - change(i, 1));
    if (last == 0.0) return std::vector<double>(unknowns_, 0.0);
    return scaled(path_.last_increment, (opening - opening_of(contact)) / last);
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
