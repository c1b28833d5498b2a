// The implicit solver's evaluation: every contact's law from the converged state at the
// current positions, the residual of the free degrees of freedom and the consistent
// Jacobian (implicit_solver.h).
#include "sim/model/contact_geometry.h"
#include "sim/solvers/implicit/implicit_solver_linear.h"
#include "sim/support/parallel.h"

#include <algorithm>
#include <cmath>

namespace rockdem::sim {

namespace {

// A frictional contact whose gap is closed to within this strain gets its closed stiffness in
// the tangent, so that Newton sees a support that the next iterate will press on.
constexpr double touch_tolerance = 1e-9;

// K += (A/ℓ) [Gn Gt] D [Gn Gt]ᵀ for local gradients of size m (row-major m × m).
void add_material_stiffness(double* k, int m, const double* gn, const double* gt, const ContactTangent& d, double scale) {
    for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c)
            k[r * m + c] += scale * (gn[r] * (d.nn * gn[c] + d.nt * gt[c]) + gt[r] * (d.tn * gn[c] + d.tt * gt[c]));
}

// Geometric terms on the translations of a disk–disk stiffness `s` (6 × 6): F_n ∂²g_n/∂d² =
// F_n s sᵀ/d and F_t ∂²g_t/∂d² = −F_t d0 (s nᵀ + n sᵀ)/d², with d = x_j − x_i.
void add_geometric_stiffness(double* s, const PairFrame& now, double distance_before, double fn, double ft) {
    const auto [dx, dy, distance, nx, ny, sx, sy] = now;
    const double g = fn / distance, h = -ft * distance_before / (distance * distance);
    const double block[2][2] = {{g * sx * sx + 2.0 * h * sx * nx, g * sx * sy + h * (sx * ny + nx * sy)},
                                {g * sy * sx + h * (sy * nx + ny * sx), g * sy * sy + 2.0 * h * sy * ny}};
    constexpr int translation[4] = {0, 1, 3, 4};
    for (int r = 0; r < 4; ++r)
        for (int q = 0; q < 4; ++q) {
            const double side = (r < 2) == (q < 2) ? 1.0 : -1.0;
            s[translation[r] * 6 + translation[q]] += side * block[r % 2][q % 2];
        }
}

}  // namespace

// Three stages: the disk–disk contacts (in parallel), the disk–wall contacts, and the
// residual from the gathered forces.
double ImplicitSolver::evaluate(bool tangent, const Control& control, StepReport* events) {
    ++run_.evaluations;
    StepReport report = with_law([&](const auto& law) { return evaluate_disk_contacts(law, tangent); });
    with_platen_law([&](const auto& law) { evaluate_wall_contacts(law, tangent, report); });
    if (events) *events = report;
    return residual_norm(control);
}

// Every disk–disk contact's law from the converged state at the current positions, its forces
// and (with `tangent`) its local stiffness; counts the softening contacts.
template <class Law>
StepReport ImplicitSolver::evaluate_disk_contacts(const Law& law, bool tangent) {
    const DiskModel& md = model_.disks;
    const DiskMotion& d = state_.disks;
    Contacts& c = state_.contacts;
    auto& states = states_of(c, law);
    const auto& converged = states_of(run_.converged, law);
    const std::int64_t count = std::int64_t(c.size());
    const double thickness = model_.thickness;
    local_stiffness_.resize(36 * c.size());
    if (tangent) tangents_.resize(c.size());
    struct Tally {
        StepReport events;
        std::int64_t softening = 0;
        std::uint64_t signature = 0;  // a sum (wrapping), so the same on any thread count
    };
    const auto evaluate_contacts = [&](std::int64_t first, std::int64_t last) {
        Tally tally;
        for (std::int64_t k = first; k < last; ++k) {
            const std::int32_t i = c.i[k], j = c.j[k];
            const PairFrame now = pair_frame(d, i, j), before_step = pair_frame(run_.converged.disks.x, run_.converged.disks.y, i, j);
            const double ri = md.radius[i], rj = md.radius[j];
            const double turn_i = d.theta[i] - run_.converged.disks.theta[i], turn_j = d.theta[j] - run_.converged.disks.theta[j];
            PairStep motion;
            motion.length = c.length[k];
            motion.opening = now.distance - c.rest_distance[k];
            motion.slip_increment = pair_step_slip(now, before_step, ri, rj, turn_i, turn_j);
            if constexpr (Law::has_couple) {
                motion.gap = now.distance - ri - rj;
                motion.rotation_increment = turn_j - turn_i;
            }
            typename Law::State state = converged[std::size_t(k)];
            const LawForces out = law.step(std::size_t(k), state, motion);
            const double area = motion.length * thickness;
            law.show(std::size_t(k), state, out, area, c.state[k]);
            const ContactTangent& d_law = out.outcome.tangent;
            if (is_bonded(state.mode) && (d_law.nn < 0.0 || d_law.tt < 0.0)) {
                ++tally.softening;
                tally.signature += (std::uint64_t(k) + 1) * 0x9E3779B97F4A7C15ull;  // Fibonacci hashing
            }
            tally.events.count(out.outcome, std::int32_t(k));
            states[k] = state;

            const double fn = out.normal_force, ft = out.shear_force;
            double gn[6], gt[6];
            pair_gradients(now, before_step.distance, ri, rj, gn, gt);
            double f[6];
            for (int r = 0; r < 6; ++r) f[r] = fn * gn[r] + ft * gt[r];  // ∂W/∂q: the disks feel −f
            if constexpr (Law::has_couple) {  // the law's couple M on θ_rel = θ_j − θ_i: ∂θ_rel/∂θ_i = −1
                f[2] -= out.moment;
                f[5] += out.moment;
            }
            c.fx[k] = -f[0];
            c.fy[k] = -f[1];
            c.moment_i[k] = -f[2];
            c.moment_j[k] = -f[5];
            if (!tangent) continue;
            double* s = &local_stiffness_[36 * k];
            std::fill(s, s + 36, 0.0);
            tangents_[k] = law.newton_tangent(std::size_t(k), state, out, motion, touch_tolerance);
            add_material_stiffness(s, 6, gn, gt, tangents_[k], area / motion.length);
            if constexpr (Law::has_couple) {
                const double kr = out.rotation_tangent;
                s[2 * 6 + 2] += kr;
                s[5 * 6 + 5] += kr;
                s[2 * 6 + 5] -= kr;
                s[5 * 6 + 2] -= kr;
            }
            add_geometric_stiffness(s, now, before_step.distance, fn, ft);
        }
        return tally;
    };
    Tally tally = parallel_reduce(count, settings_.threads, evaluate_contacts, [](Tally a, const Tally& b) {
        a.events += b.events;
        a.softening += b.softening;
        a.signature += b.signature;
        return a;
    });
    run_.softening_contacts = tally.softening;
    softening_signature_ = tally.signature;
    return tally.events;
}

// Disk–wall contacts (one row per platen), in contact order. Local unknowns x, y, θ of the
// disk and the wall's y; the wall's material point does not slide or spin.
template <class Law>
void ImplicitSolver::evaluate_wall_contacts(const Law& law, bool tangent, StepReport& report) {
    const DiskModel& md = model_.disks;
    const DiskMotion& d = state_.disks;
    WallContacts& w = state_.wall_contacts;
    const double thickness = model_.thickness;
    wall_stiffness_.resize(16 * w.size());
    for (std::size_t k = 0; k < w.size(); ++k) {
        const std::int32_t i = w.disk[k];
        const Wall& wall = model_.walls[w.wall[k]];
        const double facing = wall.facing, r = md.radius[i];
        const PlatenStep motion{w.length[k], wall_gap(md, d, wall, state_.wall_y[w.wall[k]], i), w.rest_gap[k],
                                wall_step_slip(md, d, i, facing, run_.converged.disks.x[i], run_.converged.disks.theta[i])};
        ContactState state = run_.converged.walls[k];
        const ContactOutcome outcome = law.platen_step(state, motion);
        w.state[k] = state;
        report.count(outcome, -1);  // frictional: a wall contact never breaks, so it names no break
        const double area = motion.length * thickness;
        const double fn = state.normal_stress * area, ft = state.tangential_stress * area;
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
        add_material_stiffness(s, 4, gn, gt, law.platen_newton_tangent(state, outcome, motion, touch_tolerance), area / motion.length);
    }
}

// The residual of the free degrees of freedom from the contacts' forces gathered per disk, and
// the control's misfit as its last entry; returns ‖r‖₂ of the free degrees of freedom.
double ImplicitSolver::residual_norm(const Control& control) {
    const DiskMotion& d = state_.disks;
    const Contacts& c = state_.contacts;
    const WallContacts& w = state_.wall_contacts;
    gather_contact_forces(state_, adjacency_, settings_.threads);
    const std::size_t n = d.size();
    residual_.assign(unknowns_, 0.0);
    const std::vector<double>* force[disk_dofs] = {&d.fx, &d.fy, &d.moment};
    const std::int32_t lambda = unknowns_ - 1;
    for (std::size_t k = 0; k < n; ++k)
        for (int q = 0; q < disk_dofs; ++q) {
            const std::int32_t u = unknown_[disk_dofs * k + q];
            if (u < 0 || u == lambda) continue;
            residual_[u] -= (*force[q])[k];
            if (external_[q]) residual_[u] -= (*external_[q])[k];
        }
    double norm = 0.0;
    for (std::int32_t u = 0; u < lambda; ++u) norm += residual_[u] * residual_[u];
    residual_[lambda] = constraint(control);
    double scale = 0.0;
    for (std::size_t k = 0; k < c.size(); ++k) scale += c.fx[k] * c.fx[k] + c.fy[k] * c.fy[k];
    for (std::size_t k = 0; k < w.size(); ++k) scale += w.fx[k] * w.fx[k] + w.fy[k] * w.fy[k];
    force_scale_ = std::sqrt(scale);
    return std::sqrt(norm);
}

// A tangent changed where a component moved by more than a thousandth of the contacts' modulus: a contact that
// yields, snaps or breaks, not one whose geometry moved.
std::int64_t ImplicitSolver::changed_tangents() const {
    const double tolerance = 1e-3 * modulus_;
    const std::size_t common = std::min(tangents_.size(), factored_tangents_.size());
    std::int64_t changed = std::int64_t(tangents_.size() - common);  // contacts made since
    for (std::size_t k = 0; k < common; ++k) {
        const ContactTangent &now = tangents_[k], &then = factored_tangents_[k];
        changed += std::abs(now.nn - then.nn) > tolerance || std::abs(now.nt - then.nt) > tolerance ||
                   std::abs(now.tn - then.tn) > tolerance || std::abs(now.tt - then.tt) > tolerance;
    }
    return changed;
}

// The Jacobian of (r, c) from the local stiffnesses of the last evaluation with `tangent`:
// assembled only where Newton factors it (not for a predictor that is already converged,
// nor for each line-search trial).
void ImplicitSolver::assemble_jacobian(const Control& control) {
    const DiskMotion& d = state_.disks;
    const Contacts& c = state_.contacts;
    const WallContacts& w = state_.wall_contacts;
    const std::size_t n = d.size();
    const std::int32_t lambda = unknowns_ - 1;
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
    linear_->current.resize(unknowns_, unknowns_);
    linear_->current.setFromTriplets(t.begin(), t.end());
}

}  // namespace rockdem::sim
