#include "sim/solvers/explicit/explicit_solver.h"

#include "sim/support/checks.h"

#include "sim/model/contact_geometry.h"
#include "sim/support/parallel.h"
#include "sim/support/random.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace rockdem::sim {

namespace {

double sign(double v) { return v > 0.0 ? 1.0 : v < 0.0 ? -1.0 : 0.0; }

}  // namespace

ExplicitSolver::ExplicitSolver(const Model& model, AssemblyState& state, ExplicitState& run, const ContactChoice& law,
                               const ExplicitSettings& settings)
    : SolverLaw(law, settings.wall_friction, model.thickness), model_(model), state_(state), run_(run), settings_(settings) {
    if (law_.kind == LawKind::parallel_bond && run_.started() && state_.contacts.bond_state.size() != state_.contacts.size())
        throw std::invalid_argument("a parallel-bond run goes on only from its own bond states: this state holds none");
    const bool starting = !run_.started();
    if (starting) run_.search = start_search(model_, state_);
    const DiskModel& md = model_.disks;
    const DiskMotion& d = state_.disks;
    const std::size_t n = d.size();
    inverse_mass_.resize(n);
    inverse_inertia_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        inverse_mass_[k] = 1.0 / (md.mass[k] * settings_.density_scaling);
        inverse_inertia_[k] = 1.0 / (md.inertia[k] * settings_.density_scaling);
    }
    adjacency_.build(n, state_.contacts);
    if (law_.kind == LawKind::parallel_bond) make_bond_sections(law_, model_, state_.contacts, sections_, 0);

    double top = 0.0, bottom = 0.0;
    std::size_t tops = 0, bottoms = 0;
    for (std::size_t k = 0; k < n; ++k) {
        if (md.role[k] == DiskRole::top_grip) { top += md.y0[k]; ++tops; }
        if (md.role[k] == DiskRole::bottom_grip) { bottom += md.y0[k]; ++bottoms; }
    }
    if (model_.walls.size() == 2) {
        bottom = model_.walls[0].y0;
        top = model_.walls[1].y0;
    } else if (tops > 0 && bottoms > 0) {
        top /= double(tops);
        bottom /= double(bottoms);
    }
    if (top > bottom) {
        reference_bottom_ = bottom;
        reference_span_ = top - bottom;
    }

    platen_normal_stiffness_ = platen_normal_stiffness(law_.parallel_bond, model_.thickness);
    if (starting) update_time_step();

    set_dashpots(0);
}

// Disk–wall contacts, in contact order: few (one row per platen), so not worth threads.
void ExplicitSolver::wall_forces() {
    const DiskModel& md = model_.disks;
    const DiskMotion& d = state_.disks;
    WallContacts& c = state_.wall_contacts;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const std::int32_t i = c.disk[k];
        const Wall& wall = model_.walls[c.wall[k]];
        const double length = c.length[k];
        const double nx = 0.0, ny = -wall.facing, sx = -ny, sy = nx;
        const double wall_velocity = c.wall[k] == 0 ? run_.bottom_velocity : run_.top_velocity;
        const double gap = wall_gap(md, d, wall, state_.wall_y[c.wall[k]], i);
        const double slip_rate = wall_slip_rate(md, d, i, wall.facing, wall_velocity);
        ContactState& state = c.state[k];
        with_platen_law([&](const auto& law) { law.platen_step(state, {length, gap, c.rest_gap[k], slip_rate * run_.time_step}); });
        const double area = length * model_.thickness;
        const double fn = state.normal_stress * area, ft = state.tangential_stress * area;
        c.fx[k] = fn * nx + ft * sx;
        c.fy[k] = fn * ny + ft * sy;
        c.moment[k] = md.radius[i] * ft;
    }
}

// The critical step of central differences, 2/√λ_max of M⁻¹K, with K the elastic stiffness
// of every contact (k_n = E_n t, k_t = E_t t, rotations included). λ_max comes from power
// iteration on the mass-normalized K (a Rayleigh quotient, which approaches λ_max from
// below), raised by 10 % to cover the iteration's shortfall and contacts made later.
template <class Law>
double ExplicitSolver::critical_time_step(const Law& law) const {
    const DiskModel& md = model_.disks;
    const DiskMotion& d = state_.disks;
    const Contacts& c = state_.contacts;
    const std::size_t n = d.size();
    std::vector<double> v(3 * n), w(3 * n);
    Random random(0x5eed);
    for (double& x : v) x = random.uniform(-1.0, 1.0);
    double lambda = 0.0;
    for (int iteration = 0; iteration < 64; ++iteration) {
        double norm = 0.0;
        for (double x : v) norm += x * x;
        norm = std::sqrt(norm);
        if (norm == 0.0) break;
        for (double& x : v) x /= norm;
        std::fill(w.begin(), w.end(), 0.0);
        // w = M^-1/2 K M^-1/2 v, contact by contact.
        for (std::size_t k = 0; k < c.size(); ++k) {
            const std::int32_t i = c.i[k], j = c.j[k];
            const auto [dx, dy, distance, nx, ny, sx, sy] = pair_frame(d, i, j);
            const double si = std::sqrt(inverse_mass_[i]), sj = std::sqrt(inverse_mass_[j]);
            const double ri = std::sqrt(inverse_inertia_[i]), rj = std::sqrt(inverse_inertia_[j]);
            const double ux = v[3 * j] * sj - v[3 * i] * si, uy = v[3 * j + 1] * sj - v[3 * i + 1] * si;
            const double normal = law.normal_stiffness(k) * (ux * nx + uy * ny);
            const double slip = ux * sx + uy * sy - md.radius[i] * v[3 * i + 2] * ri - md.radius[j] * v[3 * j + 2] * rj;
            const double tangential = law.shear_stiffness(k) * slip;
            if constexpr (Law::has_couple) {  // the law's bending on θ_j − θ_i
                const double bending = law.bending_stiffness(k) * (v[3 * j + 2] * rj - v[3 * i + 2] * ri);
                w[3 * i + 2] -= bending * ri;
                w[3 * j + 2] += bending * rj;
            }
            const double fx = normal * nx + tangential * sx, fy = normal * ny + tangential * sy;
            w[3 * i] -= fx * si;
            w[3 * i + 1] -= fy * si;
            w[3 * j] += fx * sj;
            w[3 * j + 1] += fy * sj;
            w[3 * i + 2] -= md.radius[i] * tangential * ri;
            w[3 * j + 2] -= md.radius[j] * tangential * rj;
        }
        if (law_.kind == LawKind::parallel_bond) platen_stiffness(v, w);
        double quotient = 0.0;
        for (std::size_t k = 0; k < v.size(); ++k) quotient += v[k] * w[k];
        lambda = std::max(lambda, quotient);
        v.swap(w);
    }
    if (lambda <= 0.0) {
        // No contact yet: the paper's law's one stiffness, the bond's platens'.
        double stiffest = 0.0;
        if constexpr (Law::has_couple) stiffest = platen_normal_stiffness_ * (1.0 + 1.0 / law_.parallel_bond.stiffness_ratio);
        else stiffest = law.normal_stiffness(0) + law.shear_stiffness(0);
        for (std::size_t k = 0; k < c.size(); ++k) stiffest = std::max(stiffest, law.normal_stiffness(k) + law.shear_stiffness(k));
        lambda = 2.0 * stiffest * *std::max_element(inverse_mass_.begin(), inverse_mass_.end());
    }
    return 2.0 / std::sqrt(1.1 * lambda);
}

// w += M^-1/2 K M^-1/2 v of the disk–platen contacts under the parallel bond, whose 2 E_c t can
// be stiffer than its bonded pairs' E_c t + λ̄ Ē_c t (the paper's law's platen contacts are as
// stiff as its pairs, E_n t, and left to the step's margin).
void ExplicitSolver::platen_stiffness(const std::vector<double>& v, std::vector<double>& w) const {
    const WallContacts& c = state_.wall_contacts;
    const double kn = platen_normal_stiffness_, ks = kn / law_.parallel_bond.stiffness_ratio;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const std::int32_t i = c.disk[k];
        const double facing = model_.walls[c.wall[k]].facing;
        const double si = std::sqrt(inverse_mass_[i]), ri = std::sqrt(inverse_inertia_[i]);
        // n = (0, −facing), s = (facing, 0): the normal term on y, the shear on x and θ.
        const double normal = kn * (-facing * v[3 * i + 1] * si);
        const double slip = -facing * v[3 * i] * si - model_.disks.radius[i] * v[3 * i + 2] * ri;
        w[3 * i + 1] += normal * -facing * si;
        w[3 * i] -= ks * slip * facing * si;
        w[3 * i + 2] -= model_.disks.radius[i] * ks * slip * ri;
    }
}

void ExplicitSolver::update_time_step() {
    run_.time_step = settings_.safety * with_law([&](const auto& law) { return critical_time_step(law); });
}

// Without viscous damping there are no dashpots to store: 16 bytes per contact, 32 MB at a
// million disks.
void ExplicitSolver::set_dashpots(std::size_t from) {
    if (settings_.viscous_damping == 0.0) return;
    const Contacts& c = state_.contacts;
    normal_dashpot_.resize(c.size());
    tangential_dashpot_.resize(c.size());
    with_law([&](const auto& law) {
        for (std::size_t k = from; k < c.size(); ++k) {
            const double mi = 1.0 / inverse_mass_[c.i[k]], mj = 1.0 / inverse_mass_[c.j[k]];
            const double reduced = mi * mj / (mi + mj);
            normal_dashpot_[k] = 2.0 * settings_.viscous_damping * std::sqrt(reduced * law.normal_stiffness(k));
            tangential_dashpot_[k] = 2.0 * settings_.viscous_damping * std::sqrt(reduced * law.shear_stiffness(k));
        }
    });
}

StepReport ExplicitSolver::step(double top_velocity, double bottom_velocity) {
    StepReport report;
    run_.top_velocity = top_velocity;
    run_.bottom_velocity = bottom_velocity;
    threads_ = thread_choice_.threads();
    with_law([&](const auto& law) { law_forces(law, states_of(state_.contacts, law), report); });
    wall_forces();
    gather_contact_forces(state_, adjacency_, threads_);
    integrate(top_velocity, bottom_velocity);
    if (run_.moved_since_search > run_.search.margin) detect_new_contacts(report);
    thread_choice_.step_done(std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count());
    return report;
}

// Every contact's force and moments through its law's policy (law_step.h), in parallel over
// contacts: the pair's motion in, the forces out, the dashpots added where it carries load.
template <class Law>
void ExplicitSolver::law_forces(const Law& law, std::vector<typename Law::State>& states, StepReport& report) {
    const DiskModel& md = model_.disks;
    DiskMotion& d = state_.disks;
    Contacts& c = state_.contacts;
    const double dt = run_.time_step, thickness = model_.thickness;
    const std::int64_t count = std::int64_t(c.size());
    const bool dashpots = !normal_dashpot_.empty();
    const auto update = [&](std::int64_t first, std::int64_t last) {
        StepReport events;
        for (std::int64_t k = first; k < last; ++k) {
            const std::int32_t i = c.i[k], j = c.j[k];
            ROCKDEM_CHECK(0 <= i && i < j && std::size_t(j) < d.size(), "a contact joins two disks of the assembly, i < j");
            const PairFrame f = pair_frame(d, i, j);
            const PairRates rate = pair_rates(md, d, i, j, f);
            // model.md §2: g_n from the creation distance, Δg_t from the contact points' velocities.
            PairStep motion;
            motion.length = c.length[k];
            motion.opening = f.distance - c.rest_distance[k];
            motion.slip_increment = rate.slip * dt;
            if constexpr (Law::has_couple) {
                motion.gap = f.distance - md.radius[i] - md.radius[j];
                motion.rotation_increment = (d.omega[j] - d.omega[i]) * dt;
            }
            const LawForces out = law.step(std::size_t(k), states[k], motion);
            events.count(out.outcome, std::int32_t(k));
            law.show(std::size_t(k), states[k], out, motion.length * thickness, c.state[k]);
            double fn = out.normal_force, ft = out.shear_force;
            if (dashpots && out.touching) {
                fn += normal_dashpot_[k] * rate.normal;
                ft += tangential_dashpot_[k] * rate.slip;
            }
            c.fx[k] = fn * f.nx + ft * f.sx;
            c.fy[k] = fn * f.ny + ft * f.sy;
            if constexpr (Law::has_couple) {
                c.moment_i[k] = md.radius[i] * ft + out.moment;
                c.moment_j[k] = md.radius[j] * ft - out.moment;
            } else {
                c.moment_i[k] = md.radius[i] * ft;
                c.moment_j[k] = md.radius[j] * ft;
            }
            // The law makes no non-finite force from a finite state: a run that goes non-finite
            // does so through its disks' motion, where first_non_finite_disk diagnoses it.
            ROCKDEM_CHECK(!std::isfinite(f.distance) || (std::isfinite(c.fx[k]) && std::isfinite(c.fy[k]) && std::isfinite(c.moment_i[k])),
                          "a finite contact geometry gives a finite contact force");
        }
        return events;
    };
    report += parallel_reduce(count, threads_, update, [](StepReport a, const StepReport& b) { return a += b; });
}

void ExplicitSolver::integrate(double top_velocity, double bottom_velocity) {
    const DiskModel& md = model_.disks;
    DiskMotion& d = state_.disks;
    const std::int64_t n = std::int64_t(d.size());
    const double dt = run_.time_step, damping = settings_.local_damping;
    const bool lateral_fixed = settings_.lateral_grips_fixed;
    const std::vector<double>&x_searched = run_.search.x_searched, &y_searched = run_.search.y_searched;
    const double* external_fx = external_fx_ ? external_fx_->data() : nullptr;
    const double* external_fy = external_fy_ ? external_fy_->data() : nullptr;
    const double* external_moment = external_moment_ ? external_moment_->data() : nullptr;
    const auto advance = [&](std::int64_t first, std::int64_t last) {
        double moved = 0.0;
        for (std::int64_t k = first; k < last; ++k) {
            // Cundall's local damping: each force component reduced by a |F| against the motion
            // relative to the grips' affine field.
            const double reference_vy = bottom_velocity + (top_velocity - bottom_velocity) * reference_height(k);
            const double unbalanced_x = external_fx ? d.fx[k] + external_fx[k] : d.fx[k];
            const double unbalanced_y = external_fy ? d.fy[k] + external_fy[k] : d.fy[k];
            const double unbalanced_moment = external_moment ? d.moment[k] + external_moment[k] : d.moment[k];
            const double fx = unbalanced_x - damping * std::abs(unbalanced_x) * sign(d.vx[k]);
            const double fy = unbalanced_y - damping * std::abs(unbalanced_y) * sign(d.vy[k] - reference_vy);
            const double m = unbalanced_moment - damping * std::abs(unbalanced_moment) * sign(d.omega[k]);
            const DiskRole role = md.role[k];
            if (role == DiskRole::free) {
                d.vy[k] += fy * inverse_mass_[k] * dt;
            } else {
                d.vy[k] = role == DiskRole::top_grip ? top_velocity : bottom_velocity;
            }
            if (role == DiskRole::free || !lateral_fixed) d.vx[k] += fx * inverse_mass_[k] * dt;
            else d.vx[k] = 0.0;
            d.omega[k] += m * inverse_inertia_[k] * dt;
            d.x[k] += d.vx[k] * dt;
            d.y[k] += d.vy[k] * dt;
            d.theta[k] += d.omega[k] * dt;
            moved = std::max(moved, std::max(std::abs(d.x[k] - x_searched[k]), std::abs(d.y[k] - y_searched[k])));
        }
        return moved;
    };
    const double moved = parallel_reduce(n, threads_, advance, [](double a, double b) { return std::max(a, b); });
    run_.moved_since_search = std::max(run_.moved_since_search, moved);
    if (model_.walls.size() == 2) {
        state_.wall_y[0] += bottom_velocity * dt;
        state_.wall_y[1] += top_velocity * dt;
        run_.moved_since_search = std::max(run_.moved_since_search, platen_moved(run_.search, state_));
    }
}

void ExplicitSolver::detect_new_contacts(StepReport& report) {
    const std::size_t before = state_.contacts.size();
    report.new_contacts = search_contacts(run_.search, model_, state_, adjacency_);
    if (report.new_contacts > 0) {
        adjacency_.build(model_.disks.size(), state_.contacts);
        if (law_.kind == LawKind::parallel_bond) make_bond_sections(law_, model_, state_.contacts, sections_, before);
        set_dashpots(before);
    }
    run_.moved_since_search = 0.0;
}

double ExplicitSolver::streamed_bytes_per_step() const {
    const double contacts = double(state_.contacts.size()), disks = double(model_.disks.size());
    constexpr double d = sizeof(double);
    // Per contact. The loop: i, j, ℓ, d0 (and both dashpots, where there is viscous damping)
    // read, the state read and written, fx, fy and both moments written. The gather: each
    // contact twice in the CSR lists (index and side), its four force components read.
    const double dashpots = normal_dashpot_.empty() ? 0.0 : 2.0 * d;
    // The parallel bond reads and writes its bond state, reads its section and writes the shown state.
    const double law_state = law_.kind == LawKind::parallel_bond
                                 ? 2.0 * sizeof(ParallelBondState) + sizeof(BondSection) + sizeof(ContactState)
                                 : 2.0 * sizeof(ContactState);
    const double per_contact = 2.0 * sizeof(std::int32_t) + 2.0 * d + dashpots + law_state + 4.0 * d +
                               2.0 * (sizeof(std::int32_t) + sizeof(std::int8_t)) + 4.0 * d;
    // Per disk. The loop reads x, y, θ, vx, vy, ω and R (each disk's neighbours are near in
    // memory, so once per step); the gather reads the CSR offset and writes fx, fy, M; the
    // integration reads those three, 1/m, 1/I, y0 (the reference height), the role and the searched
    // x, y, and reads and writes x, y, θ, vx, vy, ω.
    const double per_disk = 7.0 * d + sizeof(std::int32_t) + 3.0 * d + 3.0 * d + 3.0 * d + sizeof(DiskRole) + 2.0 * d + 12.0 * d;
    return contacts * per_contact + disks * per_disk;
}

double ExplicitSolver::stored_energy() const {
    const Contacts& c = state_.contacts;
    double e = 0.0;
    for (std::size_t k = 0; k < c.bond_state.size(); ++k) {
        const ParallelBondState& b = c.bond_state[k];
        const BondSection& s = sections_[k];
        const double contact_normal = c.state[k].normal_stress * c.length[k] * model_.thickness - b.bond_normal;
        e += 0.5 * (b.bond_normal * b.bond_normal / (s.bond_normal_stiffness * s.area) + b.bond_shear * b.bond_shear / (s.bond_shear_stiffness * s.area) +
                    b.bond_moment * b.bond_moment / (s.bond_normal_stiffness * s.inertia) + contact_normal * contact_normal / s.normal_stiffness +
                    b.contact_shear * b.contact_shear / s.shear_stiffness);
    }
    return e;
}

double ExplicitSolver::kinetic_energy() const {
    const DiskMotion& d = state_.disks;
    double e = 0.0;
    for (std::size_t k = 0; k < d.size(); ++k) {
        const double vy = d.vy[k] - (run_.bottom_velocity + (run_.top_velocity - run_.bottom_velocity) * reference_height(k));
        e += 0.5 * (d.vx[k] * d.vx[k] + vy * vy) / inverse_mass_[k] + 0.5 * d.omega[k] * d.omega[k] / inverse_inertia_[k];
    }
    return e;
}

}  // namespace rockdem::sim
