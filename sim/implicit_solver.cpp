#include "implicit_solver.h"

#include "contact_geometry.h"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rockdem::sim {

// Eigen's supernodal SparseLU with COLAMD ordering: the Jacobian is not symmetric (the shear
// yield depends on the normal stress, the control row replaces the grip's equation) and is
// indefinite past the peak, which rules out Cholesky and LDLᵀ; the pattern of a 2-D contact
// network factors with little fill.
struct ImplicitSolver::Linear {
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::SparseMatrix<double> jacobian;
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
};

const char* path_control_name(PathControl control) {
    switch (control) {
        case PathControl::dynamic: return "dynamic";
        case PathControl::displacement: return "displacement";
        case PathControl::opening: return "opening";
        case PathControl::relaxation: return "relaxation";
    }
    return "?";
}

namespace {

constexpr int disk_dofs = 3;
// A frictional contact whose gap is closed to within this strain gets its closed stiffness in
// the tangent, so that Newton sees a support that the next iterate will press on.
constexpr double touch_tolerance = 1e-9;

// The law's tangent, or the closed-contact stiffness of a frictional contact just touching.
ContactTangent newton_tangent(const ContactParams& p, const ContactUpdate& u) {
    const ContactState& s = u.state;
    if (!is_bonded(s.mode) && !s.in_touch && -(s.normal_strain + s.initial_gap_strain) > -touch_tolerance)
        return {p.normal_modulus, 0.0, 0.0, p.tangential_modulus};
    return u.tangent;
}

// K += (A/ℓ) [Gn Gt] D [Gn Gt]ᵀ for local gradients of size m (row-major m × m).
void add_material_stiffness(double* k, int m, const double* gn, const double* gt, const ContactTangent& d, double scale) {
    for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c)
            k[r * m + c] += scale * (gn[r] * (d.nn * gn[c] + d.nt * gt[c]) + gt[r] * (d.tn * gn[c] + d.tt * gt[c]));
}

}  // namespace

ImplicitSolver::ImplicitSolver(Assembly& assembly, const ContactParams& params, const ImplicitSettings& settings,
                               double height, double loading_sign, const ImplicitState* resumed)
    : a_(assembly), params_(params), settings_(settings), height_(height), sign_(loading_sign),
      search_(resumed ? ContactSearch(resumed->search) : ContactSearch(assembly)), linear_(std::make_unique<Linear>()) {
    wall_params_ = params_;
    wall_params_.friction = settings_.wall_friction;
    number_unknowns();
    // Each disk's share of the grip's motion in the affine field: its initial height over H.
    double bottom = a_.walls.size() == 2 ? a_.walls[0].y0 : 0.0;
    if (a_.walls.size() != 2) {
        double sum = 0.0;
        std::size_t count = 0;
        for (std::size_t k = 0; k < a_.disks.size(); ++k)
            if (a_.disks.role[k] == DiskRole::bottom_grip) { sum += a_.disks.y0[k]; ++count; }
        bottom = count > 0 ? sum / double(count) : 0.0;
    }
    affine_.resize(a_.disks.size());
    for (std::size_t k = 0; k < a_.disks.size(); ++k) affine_[k] = (a_.disks.y0[k] - bottom) / height_;
    adjacency_.build(a_.disks.size(), a_.contacts);
    double mean_radius = 0.0;
    for (double r : a_.disks.radius) mean_radius += r;
    mean_radius /= double(std::max<std::size_t>(a_.disks.size(), 1));
    // A spring of 1e-9 contact stiffness on every unknown, in the Jacobian only: it makes the
    // free rigid motions of loose fragments solvable (their residual is zero) and leaves the
    // equilibrium itself unchanged.
    regularization_ = 1e-9 * params_.normal_modulus * a_.thickness;
    rotational_regularization_ = regularization_ * mean_radius * mean_radius;
    if (resumed) {
        lambda_ = resumed->lambda;
        converged_ = resumed->converged;
        path_ = resumed->path;
        factorizations_ = resumed->factorizations;
        evaluations_ = resumed->evaluations;
        softening_contacts_ = resumed->softening_contacts;
        return;  // the assembly holds the forces of the converged state
    }
    path_.step = settings_.initial_step;
    save_converged();
    Control none;
    evaluate(false, none, nullptr);
}

ImplicitState ImplicitSolver::state() const {
    return {lambda_, converged_, path_, factorizations_, evaluations_, softening_contacts_, search_.state()};
}

ImplicitSolver::~ImplicitSolver() = default;

void ImplicitSolver::number_unknowns() {
    const Disks& d = a_.disks;
    const std::size_t n = d.size();
    unknown_.assign(disk_dofs * n, -1);
    // With free lateral grips nothing holds the specimen's sideways rigid motion: the x of
    // the bottom grip disk nearest its middle is fixed (no lateral load, so no reaction).
    std::int32_t pinned = -1;
    if (!settings_.lateral_grips_fixed) {
        double middle = 0.0;
        std::size_t count = 0;
        for (std::size_t k = 0; k < n; ++k)
            if (d.role[k] == DiskRole::bottom_grip) { middle += d.x0[k]; ++count; }
        middle /= double(std::max<std::size_t>(count, 1));
        for (std::size_t k = 0; k < n; ++k)
            if (d.role[k] == DiskRole::bottom_grip && (pinned < 0 || std::abs(d.x0[k] - middle) < std::abs(d.x0[pinned] - middle)))
                pinned = std::int32_t(k);
    }
    std::int32_t next = 0;
    std::vector<std::size_t> top;
    for (std::size_t k = 0; k < n; ++k) {
        const DiskRole role = d.role[k];
        const bool x_free = role == DiskRole::free || (!settings_.lateral_grips_fixed && std::int32_t(k) != pinned);
        if (x_free) unknown_[disk_dofs * k] = next++;
        if (role == DiskRole::free) unknown_[disk_dofs * k + 1] = next++;
        if (role == DiskRole::top_grip) top.push_back(k);
        unknown_[disk_dofs * k + 2] = next++;
    }
    for (std::size_t k : top) unknown_[disk_dofs * k + 1] = next;  // every top grip disk moves with λ
    unknowns_ = next + 1;
}

void ImplicitSolver::save_converged() {
    converged_.x = a_.disks.x;
    converged_.y = a_.disks.y;
    converged_.theta = a_.disks.theta;
    converged_.wall_y.clear();
    for (const Wall& w : a_.walls) converged_.wall_y.push_back(w.y);
    converged_.contacts = a_.contacts.state;
    converged_.walls = a_.wall_contacts.state;
    converged_.lambda = lambda_;
}

void ImplicitSolver::restore_converged() {
    a_.disks.x = converged_.x;
    a_.disks.y = converged_.y;
    a_.disks.theta = converged_.theta;
    for (std::size_t w = 0; w < a_.walls.size(); ++w) a_.walls[w].y = converged_.wall_y[w];
    a_.contacts.state = converged_.contacts;
    a_.wall_contacts.state = converged_.walls;
    lambda_ = converged_.lambda;
    evaluate(false, Control{}, nullptr);
}

std::vector<double> ImplicitSolver::iterate() const {
    const Disks& d = a_.disks;
    std::vector<double> z;
    z.reserve(disk_dofs * d.size() + 2);
    z.insert(z.end(), d.x.begin(), d.x.end());
    z.insert(z.end(), d.y.begin(), d.y.end());
    z.insert(z.end(), d.theta.begin(), d.theta.end());
    z.push_back(lambda_);
    z.push_back(a_.walls.size() == 2 ? a_.walls[1].y : 0.0);
    return z;
}

void ImplicitSolver::set_iterate(const std::vector<double>& base, const std::vector<double>& correction, double scale) {
    Disks& d = a_.disks;
    const std::size_t n = d.size();
    std::vector<double>* coordinate[disk_dofs] = {&d.x, &d.y, &d.theta};
    for (int c = 0; c < disk_dofs; ++c)
        for (std::size_t k = 0; k < n; ++k) {
            const std::int32_t u = unknown_[disk_dofs * k + c];
            (*coordinate[c])[k] = base[c * n + k] + (u >= 0 ? scale * correction[u] : 0.0);
        }
    const double step = scale * correction[unknowns_ - 1];
    lambda_ = base[disk_dofs * n] + step;
    if (a_.walls.size() == 2) a_.walls[1].y = base[disk_dofs * n + 1] + step;
}

double ImplicitSolver::grip_force() const {
    if (a_.walls.size() == 2) return platen_force(a_, 1);
    double f = 0.0;
    for (std::size_t k = 0; k < a_.disks.size(); ++k)
        if (a_.disks.role[k] == DiskRole::top_grip) f -= a_.disks.fy[k];
    return f;
}

double ImplicitSolver::opening_of(std::int32_t c) const {
    const Disks& d = a_.disks;
    const std::int32_t i = a_.contacts.i[c], j = a_.contacts.j[c];
    return std::hypot(d.x[j] - d.x[i], d.y[j] - d.y[i]) - a_.contacts.rest_distance[c];
}

double ImplicitSolver::constraint(const Control& control) const {
    return control.opening ? opening_of(control.contact) - control.target : lambda_ - control.target;
}

double ImplicitSolver::evaluate(bool tangent, const Control& control, StepReport* events) {
    Disks& d = a_.disks;
    Contacts& c = a_.contacts;
    WallContacts& w = a_.wall_contacts;
    const std::int64_t count = std::int64_t(c.size());
    const double thickness = a_.thickness;
    local_stiffness_.resize(36 * c.size());
    ++evaluations_;
    StepReport report;
    std::int64_t softening = 0;
#pragma omp parallel for schedule(static) num_threads(settings_.threads) reduction(merge : report) reduction(+ : softening)
    for (std::int64_t k = 0; k < count; ++k) {
        const std::int32_t i = c.i[k], j = c.j[k];
        const PairFrame now = pair_frame(d, i, j), before_step = pair_frame(converged_.x, converged_.y, i, j);
        const double ri = d.radius[i], rj = d.radius[j], length = c.length[k];
        const double strain = normal_strain(now.distance - c.rest_distance[k], length);
        const double slip = pair_step_slip(now, before_step, ri, rj, d.theta[i] - converged_.theta[i], d.theta[j] - converged_.theta[j]);
        const ContactState& before = converged_.contacts[k];
        const ContactUpdate u = update_contact(params_, length, before, strain - before.normal_strain, slip / length);
        c.state[k] = u.state;
        softening += is_bonded(u.state.mode) && (u.tangent.nn < 0.0 || u.tangent.tt < 0.0);
        report.count(u, std::int32_t(k));

        const double area = length * thickness;
        const double fn = u.state.normal_stress * area, ft = u.state.tangential_stress * area;
        double gn[6], gt[6];
        pair_gradients(now, before_step.distance, ri, rj, gn, gt);
        double f[6];
        for (int r = 0; r < 6; ++r) f[r] = fn * gn[r] + ft * gt[r];  // ∂W/∂q: the disks feel −f
        c.fx[k] = -f[0];
        c.fy[k] = -f[1];
        c.moment_i[k] = -f[2];
        c.moment_j[k] = -f[5];
        if (!tangent) continue;
        double* s = &local_stiffness_[36 * k];
        std::fill(s, s + 36, 0.0);
        add_material_stiffness(s, 6, gn, gt, newton_tangent(params_, u), area / length);
        // Geometric terms on the translations: F_n ∂²g_n/∂d² = F_n s sᵀ/d and
        // F_t ∂²g_t/∂d² = −F_t d0 (s nᵀ + n sᵀ)/d², with d = x_j − x_i.
        const auto [dx, dy, distance, nx, ny, sx, sy] = now;
        const double g = fn / distance, h = -ft * before_step.distance / (distance * distance);
        const double block[2][2] = {{g * sx * sx + 2.0 * h * sx * nx, g * sx * sy + h * (sx * ny + nx * sy)},
                                    {g * sy * sx + h * (sy * nx + ny * sx), g * sy * sy + 2.0 * h * sy * ny}};
        constexpr int translation[4] = {0, 1, 3, 4};
        for (int r = 0; r < 4; ++r)
            for (int q = 0; q < 4; ++q) {
                const double side = (r < 2) == (q < 2) ? 1.0 : -1.0;
                s[translation[r] * 6 + translation[q]] += side * block[r % 2][q % 2];
            }
    }
    softening_contacts_ = softening;

    // Disk–wall contacts (one row per platen), in contact order. Local unknowns x, y, θ of
    // the disk and the wall's y; the wall's material point does not slide or spin.
    wall_stiffness_.resize(16 * w.size());
    for (std::size_t k = 0; k < w.size(); ++k) {
        const std::int32_t i = w.disk[k];
        const Wall& wall = a_.walls[w.wall[k]];
        const double facing = wall.facing, length = w.length[k], r = d.radius[i];
        const double strain = normal_strain(wall_gap(d, wall, i) - w.rest_gap[k], length);
        const double slip = wall_step_slip(d, i, facing, converged_.x[i], converged_.theta[i]);
        const ContactState& before = converged_.walls[k];
        const ContactUpdate u = update_contact(wall_params_, length, before, strain - before.normal_strain, slip / length);
        w.state[k] = u.state;
        report.count(u, -1);  // frictional: a wall contact never breaks, so it names no break
        const double area = length * thickness;
        const double fn = u.state.normal_stress * area, ft = u.state.tangential_stress * area;
        double gn[4], gt[4];
        wall_gradients(facing, r, gn, gt);
        double f[4];
        for (int q = 0; q < 4; ++q) f[q] = fn * gn[q] + ft * gt[q];
        w.fx[k] = -f[0];
        w.fy[k] = -f[1];
        w.moment[k] = -f[2];
        if (!tangent) continue;
        double* s = &wall_stiffness_[16 * k];
        std::fill(s, s + 16, 0.0);
        add_material_stiffness(s, 4, gn, gt, newton_tangent(wall_params_, u), area / length);
    }
    if (events) *events = report;

    gather_contact_forces(a_, adjacency_, settings_.threads);
    const std::size_t n = d.size();
    residual_.assign(unknowns_, 0.0);
    const std::vector<double>* force[disk_dofs] = {&d.fx, &d.fy, &d.moment};
    const std::int32_t lambda = unknowns_ - 1;
    for (std::size_t k = 0; k < n; ++k)
        for (int q = 0; q < disk_dofs; ++q) {
            const std::int32_t u = unknown_[disk_dofs * k + q];
            if (u >= 0 && u != lambda) residual_[u] -= (*force[q])[k];
        }
    double norm = 0.0;
    for (std::int32_t u = 0; u < lambda; ++u) norm += residual_[u] * residual_[u];
    residual_[lambda] = constraint(control);
    double scale = 0.0;
    for (std::size_t k = 0; k < c.size(); ++k) scale += c.fx[k] * c.fx[k] + c.fy[k] * c.fy[k];
    for (std::size_t k = 0; k < w.size(); ++k) scale += w.fx[k] * w.fx[k] + w.fy[k] * w.fy[k];
    force_scale_ = std::sqrt(scale);

    if (tangent) {
        // Rows of the equilibrium of each unknown except λ (the grip's reaction is not an
        // equation), then the control row; contact order, so the sums are always the same.
        std::vector<Eigen::Triplet<double>>& t = linear_->triplets;
        t.clear();
        t.reserve(36 * c.size() + 16 * w.size() + std::size_t(unknowns_) + 8);
        const auto scatter = [&](const std::int32_t* dofs, int m, const double* s) {
            for (int r = 0; r < m; ++r) {
                if (dofs[r] < 0 || dofs[r] == lambda) continue;
                for (int q = 0; q < m; ++q)
                    if (dofs[q] >= 0 && s[r * m + q] != 0.0) t.emplace_back(dofs[r], dofs[q], s[r * m + q]);
            }
        };
        for (std::size_t k = 0; k < c.size(); ++k) {
            std::int32_t dofs[6];
            for (int q = 0; q < disk_dofs; ++q) {
                dofs[q] = unknown_[disk_dofs * c.i[k] + q];
                dofs[q + 3] = unknown_[disk_dofs * c.j[k] + q];
            }
            scatter(dofs, 6, &local_stiffness_[36 * k]);
        }
        for (std::size_t k = 0; k < w.size(); ++k) {
            const std::int32_t i = w.disk[k];
            const std::int32_t dofs[4] = {unknown_[disk_dofs * i], unknown_[disk_dofs * i + 1], unknown_[disk_dofs * i + 2],
                                          w.wall[k] == 1 ? lambda : -1};
            scatter(dofs, 4, &wall_stiffness_[16 * k]);
        }
        for (std::size_t k = 0; k < n; ++k)
            for (int q = 0; q < disk_dofs; ++q) {
                const std::int32_t u = unknown_[disk_dofs * k + q];
                if (u >= 0 && u != lambda) t.emplace_back(u, u, q == 2 ? rotational_regularization_ : regularization_);
            }
        if (control.opening) {
            const std::int32_t k = control.contact, i = c.i[k], j = c.j[k];
            const double dx = d.x[j] - d.x[i], dy = d.y[j] - d.y[i];
            const double distance = std::hypot(dx, dy);
            const double gn[4] = {-dx / distance, -dy / distance, dx / distance, dy / distance};
            const std::int32_t dofs[4] = {unknown_[disk_dofs * i], unknown_[disk_dofs * i + 1], unknown_[disk_dofs * j],
                                          unknown_[disk_dofs * j + 1]};
            for (int q = 0; q < 4; ++q)
                if (dofs[q] >= 0) t.emplace_back(lambda, dofs[q], gn[q]);
        } else {
            t.emplace_back(lambda, lambda, 1.0);
        }
        linear_->jacobian.resize(unknowns_, unknowns_);
        linear_->jacobian.setFromTriplets(t.begin(), t.end());
    }
    return std::sqrt(norm);
}

NewtonOutcome ImplicitSolver::newton(const Control& control, StepReport& events) {
    NewtonOutcome out;
    // The opening constraint is met once within 1e-9 of the contact's elastic-limit opening.
    const double constraint_tolerance = control.opening
        ? 1e-9 * params_.tension_strength / params_.normal_modulus * a_.contacts.length[control.contact]
        : 0.0;
    const double step_motion = std::abs(control.target - (control.opening ? opening_of(control.contact) : converged_.lambda));
    double norm = evaluate(true, control, &events);
    double first_work = -1.0, work = 0.0;
    for (;;) {
        const double floor = 1e-14 * params_.normal_modulus * a_.thickness * 1e-6;  // N: an unloaded specimen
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
            return out;
        }
        if (out.iterations >= settings_.max_iterations) return out;
        ++out.iterations;
        linear_->lu.compute(linear_->jacobian);
        ++factorizations_;
        if (linear_->lu.info() != Eigen::Success) return out;
        const Eigen::Map<const Eigen::VectorXd> r(residual_.data(), unknowns_);
        const Eigen::VectorXd solved = linear_->lu.solve(-r);
        const std::vector<double> correction(solved.data(), solved.data() + unknowns_);
        const auto force_work = [&](const Eigen::VectorXd& forces) {
            return std::abs(solved.head(unknowns_ - 1).dot(forces.head(unknowns_ - 1)));
        };
        if (first_work <= 0.0) first_work = force_work(r);
        const std::vector<double> base = iterate();
        // Backtracking line search on the merit √(‖r‖² + (k c)²), k = E_n t turning the
        // control's misfit into a force: halve the correction until the merit falls.
        const double stiffness = params_.normal_modulus * a_.thickness;
        const auto merit = [&](double force_norm) { return std::hypot(force_norm, stiffness * residual_[unknowns_ - 1]); };
        const double merit_before = merit(norm);
        double scale = 1.0;
        set_iterate(base, correction, scale);
        double trial = evaluate(true, control, &events);
        for (int cut = 0; settings_.line_search && cut < 4 && !(merit(trial) < merit_before); ++cut) {
            scale *= 0.5;
            set_iterate(base, correction, scale);
            trial = evaluate(true, control, &events);
        }
        norm = trial;
        work = scale * force_work(Eigen::Map<const Eigen::VectorXd>(residual_.data(), unknowns_));
        if (first_work <= 0.0) first_work = work;  // opening control: the step's load comes with the first correction
    }
}

// The first iterate of a displacement step: the last displacement step's increment scaled to
// this one (exact in the elastic range), or else the affine field of the grip's motion. A
// predictor that moved the grip alone would put the whole step into the contacts next to it,
// and the law could snap them before Newton has spread the strain.
std::vector<double> ImplicitSolver::predictor(double grip_step) const {
    std::vector<double> move(unknowns_, 0.0);
    const double last = path_.last_increment.empty() ? 0.0 : path_.last_increment.back();
    if (last != 0.0) {
        for (std::int32_t u = 0; u < unknowns_; ++u) move[u] = path_.last_increment[u] * (grip_step / last);
        return move;
    }
    const Disks& d = a_.disks;
    for (std::size_t k = 0; k < d.size(); ++k) {
        const std::int32_t u = unknown_[disk_dofs * k + 1];
        if (u >= 0 && u != unknowns_ - 1) move[u] = grip_step * affine_[k];
    }
    move[unknowns_ - 1] = grip_step;
    return move;
}

NewtonOutcome ImplicitSolver::solve_displacement(double displacement) {
    const NewtonOutcome out = attempt_displacement(displacement);
    if (out.converged) {
        LoadStep step;
        accept(step);
    }
    return out;
}

NewtonOutcome ImplicitSolver::attempt_displacement(double displacement) {
    Control control;
    control.target = displacement;
    set_iterate(iterate(), predictor(displacement - lambda_), 1.0);
    StepReport events;
    const NewtonOutcome out = newton(control, events);
    if (!out.converged) restore_converged();
    return out;
}

NewtonOutcome ImplicitSolver::attempt_opening(std::int32_t contact, double opening) {
    Control control;
    control.opening = true;
    control.contact = contact;
    control.target = opening;
    StepReport events;
    const NewtonOutcome out = newton(control, events);
    if (!out.converged) restore_converged();
    return out;
}

// The bonded contact furthest along its loading branch: the largest α, then the highest
// stress over strength; the lowest index among equals.
std::int32_t ImplicitSolver::most_damaged_contact(const std::vector<ContactState>* states) const {
    const Contacts& c = a_.contacts;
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

// How many more steps like the last one (as a fraction) until the first elastic bonded
// contact reaches its strength, from each contact's stress change in the last step: the
// response is linear there, so a step of that size lands on the limit.
double ImplicitSolver::steps_to_next_limit(double at_least) const {
    const Contacts& c = a_.contacts;
    double fraction = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < c.size(); ++k) {
        const ContactState &now = c.state[k], &before = converged_.contacts[k];
        if (!is_bonded(now.mode) || now.alpha_tension != before.alpha_tension ||
            now.alpha_compression != before.alpha_compression || now.alpha_shear != before.alpha_shear)
            continue;
        const double dn = now.normal_stress - before.normal_stress;
        if (dn * now.normal_stress > 0.0) {
            const double strength = now.normal_stress > 0.0 ? tension_yield(params_, now.alpha_tension)
                                                            : compression_yield(params_, now.alpha_compression);
            const double room = strength - std::abs(now.normal_stress);
            if (room > 0.0 && room / std::abs(dn) >= at_least) fraction = std::min(fraction, room / std::abs(dn));
        }
        const double dt = now.tangential_stress - before.tangential_stress;
        if (dt * now.tangential_stress > 0.0) {
            const double room = shear_yield(params_, now.alpha_shear, now.normal_stress) - std::abs(now.tangential_stress);
            if (room > 0.0 && room / std::abs(dt) >= at_least) fraction = std::min(fraction, room / std::abs(dt));
        }
    }
    return fraction;
}

std::int64_t ImplicitSolver::relax(LoadStep& step, double grip_step) {
    // Explicit steps from rest with the grips (or platens) held, until the unbalanced forces
    // have died out: the jump across a snap-back to the next equilibrium.
    ExplicitSettings dynamic = settings_.relaxation;
    dynamic.threads = settings_.threads;
    dynamic.lateral_grips_fixed = settings_.lateral_grips_fixed;
    dynamic.wall_friction = settings_.wall_friction;
    Disks& d = a_.disks;
    std::fill(d.vx.begin(), d.vx.end(), 0.0);
    std::fill(d.vy.begin(), d.vy.end(), 0.0);
    std::fill(d.omega.begin(), d.omega.end(), 0.0);
    std::int64_t steps = 0;
    {
        ExplicitSolver solver(a_, params_, dynamic);
        // The grip moves on by `grip_step` at the test's strain rate, then is held.
        const double speed = sign_ * settings_.relaxation_strain_rate * height_;
        const std::int64_t moving = std::int64_t(std::ceil(std::abs(grip_step) / (std::abs(speed) * solver.time_step())));
        const double velocity = moving > 0 ? grip_step / (double(moving) * solver.time_step()) : 0.0;
        // From the affine velocity field of the grip's motion, as the explicit test starts:
        // from rest, the grip would first stretch the contacts next to it alone.
        for (std::size_t k = 0; k < d.size(); ++k)
            if (d.role[k] == DiskRole::free) d.vy[k] = velocity * affine_[k];
        while (steps < settings_.relaxation_max_steps) {
            const bool driving = steps < moving;
            if (steps == moving) {
                // The grip stops: so does everything (kinetic damping), and the held specimen
                // settles from rest near its equilibrium instead of ringing.
                std::fill(d.vx.begin(), d.vx.end(), 0.0);
                std::fill(d.vy.begin(), d.vy.end(), 0.0);
                std::fill(d.omega.begin(), d.omega.end(), 0.0);
            }
            const StepReport r = solver.step(driving ? velocity : 0.0, 0.0);
            if (driving) lambda_ += velocity * solver.time_step();
            ++steps;
            step.events.then(r);
            if (steps % 50 == 0 && steps >= moving + 200 && unbalanced_force_ratio(a_) < settings_.relaxation_tolerance) break;
            if (steps % 1000 == 0 && first_non_finite_disk(d) >= 0) break;
        }
    }
    std::fill(d.vx.begin(), d.vx.end(), 0.0);
    std::fill(d.vy.begin(), d.vy.end(), 0.0);
    std::fill(d.omega.begin(), d.omega.end(), 0.0);
    // The explicit solver may have added contacts: start the bookkeeping afresh from here.
    search_ = ContactSearch(a_);
    adjacency_.build(d.size(), a_.contacts);
    save_converged();
    return steps;
}

LoadStep ImplicitSolver::advance() {
    LoadStep out;
    const double opening_scale = params_.tension_strength / params_.normal_modulus;  // elastic-limit strain
    for (;;) {
        if (path_.mode == PathControl::displacement) {
            double h = path_.step;
            // A hair short of the limit, so that round-off cannot carry it over.
            const double limit = path_.limit_fraction * std::abs(path_.last_increment.empty() ? 0.0 : path_.last_increment.back()) / height_ * (1.0 - 1e-9);
            if (limit >= settings_.min_step && limit < h) h = limit;
            const NewtonOutcome o = attempt_displacement(lambda_ + sign_ * h * height_);
            ++out.attempts;
            // A load drop of over a tenth in one step that no contact's law snapped for is a
            // structural snap-back: the grip cannot follow it, the opening of a contact can.
            // On the homogeneous branch the drop is the law's own softening, which the grip follows.
            const double force = grip_force();
            if (o.converged && o.unstable == 0 && !settings_.homogeneous_post_peak && std::abs(force) < 0.9 * std::abs(path_.last_force) &&
                (path_.controlled = most_damaged_contact(&converged_.contacts)) >= 0) {
                restore_converged();
                path_.mode = PathControl::opening;
                path_.opening_step = settings_.opening_step * opening_scale * a_.contacts.length[path_.controlled];
                continue;
            }
            if (o.converged) {
                path_.after_relaxation = false;
                out.control = PathControl::displacement;
                out.iterations = o.iterations;
                out.residual_ratio = o.residual_ratio;
                if (o.iterations <= 3) path_.step = std::min(settings_.max_step, 1.5 * path_.step);
                else if (o.iterations > 8) path_.step = std::max(settings_.min_step, 0.5 * path_.step);
                break;
            }
            path_.step *= 0.25;
            // Just after a relaxation jump Newton gets one try: where it failed it fails again.
            if (path_.after_relaxation) {
                path_.mode = PathControl::relaxation;
                continue;
            }
            if (path_.step >= settings_.min_step) continue;
            path_.step = settings_.initial_step;
            path_.controlled = most_damaged_contact();
            if (path_.controlled < 0) {
                path_.mode = PathControl::relaxation;
                continue;
            }
            path_.mode = PathControl::opening;
            path_.opening_step = settings_.opening_step * opening_scale * a_.contacts.length[path_.controlled];
        } else if (path_.mode == PathControl::opening) {
            const NewtonOutcome o = attempt_opening(path_.controlled, opening_of(path_.controlled) + sign_ * path_.opening_step);
            ++out.attempts;
            if (o.converged) {
                out.control = PathControl::opening;
                out.controlled_contact = path_.controlled;
                out.iterations = o.iterations;
                out.residual_ratio = o.residual_ratio;
                const double full = settings_.opening_step * opening_scale * a_.contacts.length[path_.controlled];
                if (o.iterations <= 3) path_.opening_step = std::min(20.0 * full, 1.5 * path_.opening_step);
                // Back to driving the grip once the controlled contact carries nothing more.
                const ContactState& s = a_.contacts.state[path_.controlled];
                const double strength = sign_ > 0 ? tension_yield(params_, s.alpha_tension) : compression_yield(params_, s.alpha_compression);
                if (!is_bonded(s.mode) || strength == 0.0) path_.mode = PathControl::displacement;
                break;
            }
            path_.opening_step *= 0.25;
            const double smallest = settings_.min_opening_step * opening_scale * a_.contacts.length[path_.controlled];
            if (path_.opening_step < smallest) path_.mode = PathControl::relaxation;
        } else {
            // Newton found no path here: the explicit solver carries the grip on by a step
            // and lets the specimen settle, the dynamics choosing the branch (the crack).
            out.control = PathControl::relaxation;
            out.relaxation_steps = relax(out, sign_ * settings_.max_step * height_);
            path_.after_relaxation = true;
            path_.mode = PathControl::displacement;
            path_.step = settings_.initial_step;
            // Polish the relaxed state into an equilibrium at the held grip displacement,
            // unless contacts still compete: Newton would not settle that either.
            evaluate(false, Control{}, nullptr);
            if (softening_contacts_ <= 1) {
                const NewtonOutcome o = attempt_displacement(lambda_);
                out.iterations = o.iterations;
            }
            out.residual_ratio = unbalanced_force_ratio(a_);
            break;
        }
    }
    accept(out);
    // Several contacts softening at once: the path branches (a homogeneous state that would
    // localize, contacts that compete). The static solution alone cannot tell which branch is
    // stable; the explicit solver carries the next step and its dynamics choose.
    if (softening_contacts_ > 1 && path_.mode != PathControl::opening && !settings_.homogeneous_post_peak) path_.mode = PathControl::relaxation;
    return out;
}

// The bookkeeping of an accepted step: its events, what the next step predicts from it, the
// new contacts it brings into reach; then it is the converged state.
void ImplicitSolver::accept(LoadStep& out) {
    StepReport events;
    evaluate(false, Control{}, &events);
    if (out.control != PathControl::relaxation) out.events = events;
    path_.last_force = grip_force();
    const bool driven = out.control == PathControl::displacement;
    // Contacts already at their limit (closer than a smallest step) do not cut the next step.
    const double last = std::abs(lambda_ - converged_.lambda) / height_;
    path_.limit_fraction = driven && last > 0.0 ? steps_to_next_limit(settings_.min_step / last) : 0.0;
    path_.last_increment.assign(driven ? unknowns_ : 0, 0.0);
    if (driven) {
        const Disks& d = a_.disks;
        const std::vector<double>* now[disk_dofs] = {&d.x, &d.y, &d.theta};
        const std::vector<double>* before[disk_dofs] = {&converged_.x, &converged_.y, &converged_.theta};
        for (std::size_t k = 0; k < d.size(); ++k)
            for (int q = 0; q < disk_dofs; ++q)
                if (const std::int32_t u = unknown_[disk_dofs * k + q]; u >= 0) path_.last_increment[u] = (*now[q])[k] - (*before[q])[k];
        path_.last_increment.back() = lambda_ - converged_.lambda;
    }
    if (search_.largest_move(a_) > search_.margin()) {
        out.events.new_contacts = search_.search(a_);
        if (out.events.new_contacts > 0) adjacency_.build(a_.disks.size(), a_.contacts);
        // The new contacts (and disk–wall contacts) start from their creation state: evaluate
        // steps every contact from its converged state, which they need too.
        converged_.contacts.insert(converged_.contacts.end(), a_.contacts.state.begin() + std::ptrdiff_t(converged_.contacts.size()), a_.contacts.state.end());
        converged_.walls.insert(converged_.walls.end(), a_.wall_contacts.state.begin() + std::ptrdiff_t(converged_.walls.size()), a_.wall_contacts.state.end());
        evaluate(false, Control{}, nullptr);
    }
    save_converged();
}

}  // namespace rockdem::sim
