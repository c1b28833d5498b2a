// The implicit quasi-static solver: Newton–Raphson on the contact network, no inertia and no
// damping to tune (paper §2: penalty contact elements solved statically).
//
// Unknowns are (u_x, u_y, θ) of every free disk and one load parameter λ, the displacement of
// the top grip (or top platen) from its start; the bottom grip or platen is fixed. Each load
// step solves
//     r(q, λ) = 0                     equilibrium of every free degree of freedom,
//     c(q, λ) = 0                     the path control:
//        displacement control   λ − λ_target                         (the grip is driven),
//        opening control        g_n,c − g_target of one contact c    (λ is unknown: snap-back),
// with the consistent tangent: each contact's algorithmic tangent (contact_law.h) through the
// gradients of g_n and g_t, plus the geometric terms F_n ∂²g_n + F_t ∂²g_t, so rigid rotations
// of fragments carry their forces with them. The law is re-evaluated from the state of the
// last converged step at every iteration (backward Euler per step).
//
// Within a step the tangential displacement is g_t = g_t,0 + d_0 Δφ − R_i Δθ_i − R_j Δθ_j, with
// Δφ the rotation of the line of centres and d_0 the centre distance at the step's start: the
// explicit solver's ∫ (v_rel · s − R_i ω_i − R_j ω_j) dt for a step, made a function of the
// positions so that it has a gradient.
#pragma once

#include "sim/model/assembly.h"
#include "sim/law/contact_events.h"
#include "sim/law/contact_law.h"
#include "sim/packing/contact_search.h"
#include "sim/solvers/explicit/explicit_solver.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace rockdem::sim {

struct ImplicitSettings {
    // Load steps under displacement control, as strain of the grip separation over H.
    double initial_step = 2e-5;
    double min_step = 1e-8;
    double max_step = 5e-5;
    // Opening control: steps of the controlled contact's opening, as a fraction of its
    // opening at the elastic limit (σ_T ℓ / E_n).
    double opening_step = 0.05;
    double min_opening_step = 1e-3;
    // Convergence needs both: ‖r‖ ≤ force_tolerance × ‖contact forces‖, and the work of the
    // residual on the last correction ≤ energy_tolerance × that of the first.
    double force_tolerance = 1e-7;
    double energy_tolerance = 1e-9;
    int max_iterations = 25;
    bool line_search = true;
    int threads = 1;                   // contact evaluation
    bool lateral_grips_fixed = false;
    double wall_friction = 0.5;
    // Where several bonded contacts soften at once the path branches. By default the explicit
    // solver carries that step and its dynamics pick the branch (one row localizes); with this
    // set, Newton stays on the homogeneous equilibrium (a perfect lattice then follows its
    // contacts' law to the end, paper fig. 15).
    bool homogeneous_post_peak = false;
    // A dynamic-relaxation jump (explicit steps with these settings, the grips held) ends
    // when the unbalanced-force ratio falls below relaxation_tolerance, or past the peak
    // post_peak_relaxation_tolerance. Before the peak the jumps decide which contacts of a
    // lattice's rows snap and so the peak itself: the hexagonal Kimachi lattice's came out 1.3 %
    // lower with its pre-peak jumps settled to 1e-3. Past it the path is a chaotic sequence of
    // cracks whichever the tolerance, and the jumps of the Kimachi random packing took 30,200
    // explicit steps settled to 1e-4, 16,750 to 1e-3 (its whole explicit test takes 10,703).
    ExplicitSettings relaxation;
    double relaxation_strain_rate = 1.0;  // 1/s, of the grip while the explicit solver carries it
    double relaxation_tolerance = 1e-4;
    double post_peak_relaxation_tolerance = 1e-3;
    std::int64_t relaxation_max_steps = 50'000;
    // A jump's grip travel is max_step; one from the running peak that drops the force is
    // redone with half the travel while it drops, down to this fraction of max_step (1: never).
    double min_jump_fraction = 0.125;
    // From this many unknowns on, a displacement step's Jacobian without softening contacts
    // is solved by GMRES with an algebraic multigrid preconditioner instead of a sparse LU.
    std::int64_t multigrid_unknowns = 20'000;
};

// How a load step was solved (recorded in every curve row).
enum class PathControl : std::uint8_t {
    dynamic,       // an explicit solver step
    displacement,  // Newton, grip displacement prescribed
    opening,       // Newton, the opening of one contact prescribed, the grip displacement unknown
    relaxation,    // dynamic relaxation with the grips held, where Newton found no path
};

const char* path_control_name(PathControl control);

struct LoadStep {
    StepReport events;            // contact events of the step (counts)
    PathControl control = PathControl::displacement;
    std::int32_t iterations = 0;  // Newton iterations of the accepted solve (all tries: attempts)
    std::int32_t attempts = 0;    // solves tried (step cuts and control switches included)
    std::int32_t controlled_contact = -1;
    std::int64_t relaxation_steps = 0;
    std::int32_t capped_relaxations = 0;  // jumps that ended on relaxation_max_steps, unbalanced
    double residual_ratio = 0.0;  // ‖r‖ / ‖contact forces‖ at the accepted state
};

// The last converged state: a failed Newton solve returns to it, and each iterate's law is
// evaluated from its contact states (backward Euler per step).
struct ConvergedState {
    DiskMotion disks;  // positions and angles only (x, y, θ): no velocities, no resultants
    std::vector<double> wall_y;
    std::vector<ContactState> contacts, walls;
    std::vector<ParallelBondState> bonds;  // under the parallel bond, per contact (else empty)
    double lambda = 0.0;
};

// Where each law's converged per-contact states live.
inline const std::vector<ContactState>& states_of(const ConvergedState& c, const NardinLaw&) { return c.contacts; }
inline const std::vector<ParallelBondState>& states_of(const ConvergedState& c, const ParallelBondLaw&) { return c.bonds; }

// The path controller's state: how the next load step is taken.
struct PathState {
    PathControl mode = PathControl::displacement;
    double step = 0.0;             // strain of the next displacement step
    bool after_relaxation = false;
    // After a relaxation jump Newton gets one try, unless such tries have been failing: after
    // k failures in a row the next 2^k − 1 jumps follow without one (a crack running through
    // the lattice fails them step after step, each costing several factorizations).
    std::int32_t failed_tries = 0;
    std::int32_t tries_skipped = 0;   // jumps since the last try
    // Switches to opening control that failed in a row (to a relaxation jump), and the
    // switches skipped since, as for the tries after a jump.
    std::int32_t failed_openings = 0;
    std::int32_t openings_skipped = 0;
    // Polishes of a jump's state that failed in a row, and the ones skipped since.
    std::int32_t failed_polishes = 0;
    std::int32_t polishes_skipped = 0;
    // Which contacts were softening where the last relaxation jump started, if it left them
    // whole (nothing broke, the held state settled into an equilibrium): the dynamics kept the
    // homogeneous branch there, and Newton follows it while the same ones soften (0: none).
    std::uint64_t homogeneous_softening = 0;
    double opening_step = 0.0;     // m, the next opening step
    std::int32_t controlled = -1;  // the contact of opening control
    std::vector<double> last_increment;  // unknowns' change in the last step under this control, or jump (empty: none)
    // What the displacement predictor scales: the unknowns' change to now from the last anchor
    // before now, an anchor being a displacement step that converged far below the tolerance
    // (empty: none, take last_increment). A step that converged without a correction keeps
    // the residual it inherited; its increment holds that step's error, and a corrected
    // step's holds the removal of the error before it, so the last increment alone carried
    // each error on into the next prediction (measured on the elastic Tako packing: every
    // other step corrected).
    std::vector<double> secant;
    bool secant_open = false;  // the state now is no anchor: the next accepted step extends the secant
    // The unknowns' change between the last two anchors, and between the two before (empty:
    // none): with them the predictor extrapolates the quadratic through three anchors.
    std::vector<double> chord, earlier_chord;
    double last_force = 0.0;       // grip force of the last accepted step
    double peak_force = 0.0;       // the largest |grip force| of the accepted steps
    double limit_fraction = 0.0;   // steps like the last until the next softening limit (0: none known)
    double jump_fraction = 1.0;    // of max_step: the grip's travel in the next relaxation jump
};

// The Jacobian whose factorization modified Newton goes on using (ImplicitSolver::Linear), in
// compressed columns: a run resumed from a checkpoint factors it again and so goes on bit for bit
// (without it the resumed run's first correction was a fresh factorization's, the uninterrupted
// run's the stale one's: the parallel bond's curves parted at 1e-9 from there).
struct FactoredJacobian {
    std::int64_t rows = 0;
    std::vector<std::int32_t> outer, inner;
    std::vector<double> values;
    std::int32_t unknowns = -1, contact = -1;  // −1 unknowns: none factored
    bool opening = false, multigrid = false;
    double krylov_spent = 0.0;               // GMRES iterations spent on it so far
    std::vector<double> tangents;             // the contacts' tangents it was made with (nn, nt, tn, tt each)
};

// Everything an implicit run carries from one load step to the next besides the assembly's
// state: the solver steps it in place, and with it (and the assembly's state) a run continues
// bit for bit (a checkpoint holds both, the factored Jacobian from factored_jacobian()).
struct ImplicitState {
    double lambda = 0.0;  // m, the grip's displacement
    ConvergedState converged;
    PathState path;
    FactoredJacobian factored;  // filled only for a checkpoint
    std::int64_t factorizations = 0, multigrid_builds = 0, evaluations = 0, softening_contacts = 0;
    SearchState search;

    bool started() const { return !converged.disks.x.empty(); }  // a converged state saved
};

struct NewtonOutcome {
    bool converged = false;
    std::int64_t unstable = 0;      // contacts whose law snapped at the converged state
    std::int32_t iterations = 0;
    double residual_ratio = 0.0;
    double start_residual = 0.0;    // ‖r‖₂ at the predictor
    double best_merit = std::numeric_limits<double>::infinity();  // the lowest merit of its corrections' iterates
    StepReport events;              // of the converged state (Newton's last evaluation was of it)
};

struct MultigridLayout;  // implicit_solver_linear.h

class ImplicitSolver : SolverLaw {
public:
    // Steps `state` of a specimen of `model`, carrying `run` (both outlive the solver): a run
    // not started (ImplicitState{}) starts from the state as it is, in equilibrium; a started
    // one (a checkpoint's) goes on from its last converged state. `law`: the paper's (a
    // ContactParams) or the parallel bond, as for the explicit solver. `height`: H, to turn the
    // step sizes (strains) into grip displacements; `loading_sign`: +1 to pull the grips
    // apart, −1 to push them together.
    ImplicitSolver(const Model& model, AssemblyState& state, ImplicitState& run, const ContactChoice& law,
                   const ImplicitSettings& settings, double height, double loading_sign);
    ~ImplicitSolver();

    // One accepted load step along the path: displacement control with adaptive steps that
    // land on the next elastic limit from which a law softens; where Newton fails at the
    // smallest step, opening control of the most damaged contact; where that fails too, a
    // dynamic-relaxation jump.
    LoadStep advance();

    // Newton to equilibrium with the grip at `displacement` (m from its start), accepted as
    // the next converged state; on failure the last converged state is restored.
    NewtonOutcome solve_displacement(double displacement);

    // Loads on the disks besides their contacts' (N and N m, per disk: a boundary-value
    // problem's tractions and excavation support), in every residual from the next solve on;
    // the vectors outlive the solver; null: none. Under them solve_displacement(0) is the
    // equilibrium of a specimen without grips.
    void set_external_forces(const std::vector<double>* fx, const std::vector<double>* fy, const std::vector<double>* moment) {
        external_[0] = fx;
        external_[1] = fy;
        external_[2] = moment;
    }

    // The factored Jacobian as it stands, for a checkpoint.
    FactoredJacobian factored_jacobian() const;

    double grip_displacement() const { return run_.lambda; }
    std::int64_t factorizations() const { return run_.factorizations; }  // sparse LU
    std::int64_t multigrid_builds() const { return run_.multigrid_builds; }
    std::int64_t evaluations() const { return run_.evaluations; }  // of every contact's law

private:
    struct Control {
        bool opening = false;
        std::int32_t contact = -1;
        double target = 0.0;
    };
    void number_unknowns();
    // The path controller, one try in each mode: true once a load step is accepted in `out`;
    // false after switching mode or cutting the step, for the next try.
    bool try_displacement_step(LoadStep& out);
    bool try_opening_step(LoadStep& out);
    void switch_to_opening();
    void relaxation_step(LoadStep& out);  // always accepted
    void jump_from_peak(LoadStep& out);
    double elastic_limit_strain() const;
    NewtonOutcome attempt_displacement(double displacement, bool curved);
    // Newton with the opening g_n of `contact` at `opening` (m), the grip displacement unknown.
    NewtonOutcome attempt_opening(std::int32_t contact, double opening);
    void accept(LoadStep& step);
    // Searches for contacts once a disk has moved a margin; true if it added any (of either
    // kind), counting the disk–disk ones into `new_disk_contacts`.
    bool add_contacts_in_reach(std::int32_t* new_disk_contacts = nullptr);
    void save_converged();
    void restart_from_assembly();
    void restore_converged();
    // Contact states and forces at the current positions (from the converged states); with
    // `tangent`, also each contact's local stiffness. Returns ‖r‖₂ of the free degrees of freedom.
    double evaluate(bool tangent, const Control& control, StepReport* events);
    template <class Law>
    StepReport evaluate_disk_contacts(const Law& law, bool tangent);
    template <class Law>
    void evaluate_wall_contacts(const Law& law, bool tangent, StepReport& report);
    void make_sections();  // under the parallel bond, every contact's (and bond states where missing)
    void restore_factorization();  // a resumed run's, from run_.factored
    double residual_norm(const Control& control);
    void assemble_jacobian(const Control& control);  // into Linear::current
    double constraint(const Control& control) const;
    struct Linear;  // the Jacobian and its LU or multigrid hierarchy (Eigen, kept out of this header)
    void set_iterate(const std::vector<double>& base, const std::vector<double>& correction, double scale);
    std::vector<double> iterate() const;
    std::vector<double> predictor(double grip_step, bool curved) const;
    std::vector<double> opening_predictor(std::int32_t contact, double opening) const;
    std::vector<double> scaled(const std::vector<double>& increment, double factor) const;  // increment × factor
    std::vector<double> increment_from(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& theta,
                                       double lambda) const;
    double correction_scale(const double* correction) const;  // (0, 1], of the unknowns' correction
    NewtonOutcome newton(const Control& control, StepReport& events);
    struct NewtonRun;  // newton's stages and bookkeeping (implicit_newton.cpp)
    // Whether the Jacobian about to be factored gets a multigrid hierarchy (making its layout
    // on first use): a large system under displacement control whose contacts all harden and
    // none of whose bonds has broken.
    bool multigrid_applies(const Control& control);
    std::unique_ptr<MultigridLayout> multigrid_layout() const;
    std::int32_t most_damaged_contact(const std::vector<ContactState>* states = nullptr) const;
    double grip_force() const;  // N, the specimen's pull on the top grip or platen
    // The next elastic limit from which a contact's law softens, along the last step's
    // direction: in steps like it (at least `at_least`; infinity where none).
    double steps_to_next_limit(double at_least) const;
    // Explicit steps: the grip carried on by `grip_step` (m), then held until the
    // unbalanced-force ratio falls below `tolerance` (or the jump ends otherwise).
    std::int64_t relax(LoadStep& step, double grip_step, double tolerance);
    struct Relaxation;  // relax's stages (implicit_path.cpp)
    // A jump starts past the peak where the grip force is below this fraction of its largest.
    static constexpr double past_peak_fraction = 0.9;
    // A jump that ends below this fraction of its start force has dropped (jump_from_peak).
    static constexpr double drop_fraction = 0.9;
    double opening_of(std::int32_t contact) const;  // g_n = d − d0, m

    const Model& model_;
    AssemblyState& state_;
    ImplicitState& run_;
    // Pa: the modulus that scales the contacts' stiffness (stiffness_modulus), for tolerances.
    const double modulus_;
    const ImplicitSettings settings_;
    const double height_, sign_;

    // Degrees of freedom: unknown_[3k + {0,1,2}] is the index of disk k's x, y, θ among the
    // unknowns, −1 where fixed; λ is the last unknown.
    std::vector<std::int32_t> unknown_;
    std::int32_t unknowns_ = 0;
    std::vector<std::uint8_t> translation_;  // per unknown: an x, a y or λ (not a rotation)
    double largest_move_ = 0.0;              // m, of a disk in one Newton correction

    // Per contact: the 6 × 6 (disk–disk) or 4 × 4 (disk–wall) local stiffness of the last
    // evaluation, filled in parallel and assembled in contact order.
    std::vector<double> local_stiffness_, wall_stiffness_;
    // Per disk–disk contact: the law's tangent at the last evaluation with `tangent`, and at the
    // evaluation whose Jacobian was last factored. How many differ predicts the cost of GMRES on
    // that factorization (newton).
    std::vector<ContactTangent> tangents_, factored_tangents_;
    std::int64_t changed_tangents() const;  // contacts whose tangent is not the factored one's
    Adjacency adjacency_;
    std::vector<double> residual_;  // (r of the free degrees of freedom, c)
    std::unique_ptr<Linear> linear_;
    std::uint64_t softening_signature_ = 0;  // which ones: a sum of their indices hashed, 0 for none
    double force_scale_ = 0.0;  // ‖contact forces‖₂ of the last evaluation
    // N: the residual's floor from the disks' coordinates, each a double rounded to ε/2 of its
    // magnitude: a contact's force is known to E_n t ε |x| / 2 at best, whatever Newton does
    // (summed in quadrature over the contacts). Measured on the Tako lattice of 80,000 disks
    // (0.4 m tall): corrections stopped at 3.9e-5 N (this estimate: 5.3e-5 N), 5e-8 of the
    // forces of its first step (strain 8e-7); on 200,000 disks at 1.0e-4 N (1.3e-4 N).
    double roundoff_force_ = 0.0;
    double regularization_ = 0.0, rotational_regularization_ = 0.0;

    // The predictor's residual of this load step's last failed displacement attempt, and that
    // attempt's and the last failed opening attempt's lowest merit (0: none).
    double failed_start_residual_ = 0.0;
    double failed_best_merit_ = 0.0, failed_opening_merit_ = 0.0;
    std::vector<double> affine_;  // per disk: (y0 − y0 of the bottom grip) / H
    const std::vector<double>* external_[3] = {nullptr, nullptr, nullptr};  // fx, fy, moment
};

}  // namespace rockdem::sim
