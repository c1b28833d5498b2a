#include "explicit_solver.h"

#include "packing.h"
#include "random.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rockdem::sim {

namespace {

double sign(double v) { return v > 0.0 ? 1.0 : v < 0.0 ? -1.0 : 0.0; }

std::uint64_t pair_key(std::int32_t i, std::int32_t j, std::size_t disks) {
    return std::uint64_t(i) * std::uint64_t(disks) + std::uint64_t(j);
}

}  // namespace

ExplicitSolver::ExplicitSolver(Assembly& assembly, const ContactParams& params, const ExplicitSettings& settings)
    : a_(assembly), params_(params), settings_(settings) {
    const Disks& d = a_.disks;
    const std::size_t n = d.size();
    inverse_mass_.resize(n);
    inverse_inertia_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        inverse_mass_[k] = 1.0 / (d.mass[k] * settings_.density_scaling);
        inverse_inertia_[k] = 1.0 / (d.inertia[k] * settings_.density_scaling);
    }
    adjacency_.build(n, a_.contacts);

    double top = 0.0, bottom = 0.0;
    std::size_t tops = 0, bottoms = 0;
    for (std::size_t k = 0; k < n; ++k) {
        if (d.role[k] == DiskRole::top_grip) { top += d.y0[k]; ++tops; }
        if (d.role[k] == DiskRole::bottom_grip) { bottom += d.y0[k]; ++bottoms; }
    }
    reference_height_.assign(n, 0.0);
    if (a_.walls.size() == 2) {
        bottom = a_.walls[0].y0;
        top = a_.walls[1].y0;
    } else if (tops > 0 && bottoms > 0) {
        top /= double(tops);
        bottom /= double(bottoms);
    }
    if (top > bottom)
        for (std::size_t k = 0; k < n; ++k) reference_height_[k] = (d.y0[k] - bottom) / (top - bottom);

    dt_ = settings_.safety * critical_time_step();

    double radius_sum = 0.0;
    for (double r : d.radius) radius_sum += r;
    detection_margin_ = 0.1 * radius_sum / double(std::max<std::size_t>(n, 1));
    x_searched_ = d.x;
    y_searched_ = d.y;
    for (std::size_t c = 0; c < a_.contacts.size(); ++c) pair_keys_.push_back(pair_key(a_.contacts.i[c], a_.contacts.j[c], n));
    std::sort(pair_keys_.begin(), pair_keys_.end());
    set_dashpots(0);
    wall_contact_of_.assign(a_.walls.size() * n, -1);
    for (std::size_t c = 0; c < a_.wall_contacts.size(); ++c)
        wall_contact_of_[a_.wall_contacts.wall[c] * n + a_.wall_contacts.disk[c]] = std::int32_t(c);
    add_wall_contacts();
    wall_params_ = params_;
    wall_params_.friction = settings_.wall_friction;
}

void ExplicitSolver::add_wall_contacts() {
    const Disks& d = a_.disks;
    const std::size_t n = d.size();
    for (std::size_t w = 0; w < a_.walls.size(); ++w)
        for (std::size_t k = 0; k < n; ++k)
            if (wall_contact_of_[w * n + k] < 0 && wall_gap(d, a_.walls[w], std::int32_t(k)) < 2.0 * detection_margin_) {
                wall_contact_of_[w * n + k] = std::int32_t(a_.wall_contacts.size());
                a_.wall_contacts.add(d, a_.walls, std::int32_t(k), std::int32_t(w));
            }
}

// Disk–wall contacts, in contact order: few (one row per platen), so not worth threads.
void ExplicitSolver::wall_forces() {
    const Disks& d = a_.disks;
    WallContacts& c = a_.wall_contacts;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const std::int32_t i = c.disk[k];
        const Wall& wall = a_.walls[c.wall[k]];
        const double length = c.length[k];
        // The normal points from the disk to the wall; the wall's material point does not spin.
        const double nx = 0.0, ny = -wall.facing, sx = -ny, sy = nx;
        const double wall_velocity = c.wall[k] == 0 ? bottom_velocity_ : top_velocity_;
        const double normal_strain = (wall_gap(d, wall, i) - c.rest_gap[k]) / length;
        const double slip_rate = (0.0 - d.vx[i]) * sx + (wall_velocity - d.vy[i]) * sy - d.radius[i] * d.omega[i];
        ContactState& state = c.state[k];
        state = update_contact(wall_params_, length, state, normal_strain - state.normal_strain, slip_rate * dt_ / length).state;
        const double area = length * a_.thickness;
        const double fn = state.normal_stress * area, ft = state.tangential_stress * area;
        c.fx[k] = fn * nx + ft * sx;
        c.fy[k] = fn * ny + ft * sy;
        c.moment[k] = d.radius[i] * ft;
    }
}

double ExplicitSolver::wall_force(std::size_t wall) const {
    const WallContacts& c = a_.wall_contacts;
    double f = 0.0;
    for (std::size_t k = 0; k < c.size(); ++k)
        if (std::size_t(c.wall[k]) == wall) f -= c.fy[k];
    return f;
}

// The critical step of central differences, 2/√λ_max of M⁻¹K, with K the elastic stiffness
// of every contact (k_n = E_n t, k_t = E_t t, rotations included). λ_max comes from power
// iteration on the mass-normalized K (a Rayleigh quotient, which approaches λ_max from
// below), raised by 10 % to cover the iteration's shortfall and contacts made later.
double ExplicitSolver::critical_time_step() const {
    const Disks& d = a_.disks;
    const Contacts& c = a_.contacts;
    const std::size_t n = d.size();
    const double kn = params_.normal_modulus * a_.thickness, kt = params_.tangential_modulus * a_.thickness;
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
            const double dx = d.x[j] - d.x[i], dy = d.y[j] - d.y[i];
            const double distance = std::sqrt(dx * dx + dy * dy);
            const double nx = dx / distance, ny = dy / distance, sx = -ny, sy = nx;
            const double si = std::sqrt(inverse_mass_[i]), sj = std::sqrt(inverse_mass_[j]);
            const double ri = std::sqrt(inverse_inertia_[i]), rj = std::sqrt(inverse_inertia_[j]);
            const double ux = v[3 * j] * sj - v[3 * i] * si, uy = v[3 * j + 1] * sj - v[3 * i + 1] * si;
            const double normal = kn * (ux * nx + uy * ny);
            const double slip = ux * sx + uy * sy - d.radius[i] * v[3 * i + 2] * ri - d.radius[j] * v[3 * j + 2] * rj;
            const double tangential = kt * slip;
            const double fx = normal * nx + tangential * sx, fy = normal * ny + tangential * sy;
            w[3 * i] -= fx * si;
            w[3 * i + 1] -= fy * si;
            w[3 * j] += fx * sj;
            w[3 * j + 1] += fy * sj;
            w[3 * i + 2] -= d.radius[i] * tangential * ri;
            w[3 * j + 2] -= d.radius[j] * tangential * rj;
        }
        double quotient = 0.0;
        for (std::size_t k = 0; k < v.size(); ++k) quotient += v[k] * w[k];
        lambda = std::max(lambda, quotient);
        v.swap(w);
    }
    if (lambda <= 0.0) lambda = 2.0 * (kn + kt) * *std::max_element(inverse_mass_.begin(), inverse_mass_.end());
    return 2.0 / std::sqrt(1.1 * lambda);
}

void ExplicitSolver::set_dashpots(std::size_t from) {
    const Contacts& c = a_.contacts;
    normal_dashpot_.resize(c.size());
    tangential_dashpot_.resize(c.size());
    const double kn = params_.normal_modulus * a_.thickness, kt = params_.tangential_modulus * a_.thickness;
    for (std::size_t k = from; k < c.size(); ++k) {
        const double mi = 1.0 / inverse_mass_[c.i[k]], mj = 1.0 / inverse_mass_[c.j[k]];
        const double reduced = mi * mj / (mi + mj);
        normal_dashpot_[k] = 2.0 * settings_.viscous_damping * std::sqrt(reduced * kn);
        tangential_dashpot_[k] = 2.0 * settings_.viscous_damping * std::sqrt(reduced * kt);
    }
}

StepReport ExplicitSolver::step(double top_velocity, double bottom_velocity) {
    StepReport report;
    top_velocity_ = top_velocity;
    bottom_velocity_ = bottom_velocity;
    contact_forces(report);
    wall_forces();
    gather();
    integrate(top_velocity, bottom_velocity);
    if (moved_since_search_ > detection_margin_) detect_new_contacts(report);
    return report;
}

void ExplicitSolver::contact_forces(StepReport& report) {
    Disks& d = a_.disks;
    Contacts& c = a_.contacts;
    const double dt = dt_, thickness = a_.thickness;
    const std::int64_t count = std::int64_t(c.size());
    std::int64_t yielded = 0, softened = 0, broken_t = 0, broken_s = 0, reclosed = 0, unstable = 0;
    std::int32_t first_broken = std::numeric_limits<std::int32_t>::max();
    const std::uint32_t yield_events = event_yield_tension | event_yield_compression | event_yield_shear;
    const std::uint32_t softened_events = event_softened_tension | event_softened_compression | event_softened_shear;
#pragma omp parallel for schedule(static) num_threads(settings_.threads) \
    reduction(+ : yielded, softened, broken_t, broken_s, reclosed, unstable) reduction(min : first_broken)
    for (std::int64_t k = 0; k < count; ++k) {
        const std::int32_t i = c.i[k], j = c.j[k];
        const double dx = d.x[j] - d.x[i], dy = d.y[j] - d.y[i];
        const double distance = std::sqrt(dx * dx + dy * dy);
        const double nx = dx / distance, ny = dy / distance;
        const double sx = -ny, sy = nx;
        const double length = c.length[k];
        ContactState& state = c.state[k];
        // model.md §2: g_n from the creation distance, Δg_t from the contact points' velocities.
        const double normal_strain = (distance - c.rest_distance[k]) / length;
        const double dvx = d.vx[j] - d.vx[i], dvy = d.vy[j] - d.vy[i];
        const double slip_rate = dvx * sx + dvy * sy - (d.radius[i] * d.omega[i] + d.radius[j] * d.omega[j]);
        const ContactUpdate u = update_contact(params_, length, state, normal_strain - state.normal_strain, slip_rate * dt / length);
        state = u.state;

        const std::uint32_t e = u.events;
        yielded += (e & yield_events) != 0;
        softened += (e & softened_events) != 0;
        broken_t += (e & event_broken_tension) != 0;
        broken_s += (e & event_broken_shear) != 0;
        reclosed += (e & event_reclosed) != 0;
        unstable += u.unstable;
        if (e & (event_broken_tension | event_broken_shear)) first_broken = std::min(first_broken, std::int32_t(k));

        const double area = length * thickness;  // w t
        double fn = state.normal_stress * area;  // positive pulls the disks together
        double ft = state.tangential_stress * area;
        if (is_bonded(state.mode) || state.in_touch) {
            fn += normal_dashpot_[k] * (dvx * nx + dvy * ny);
            ft += tangential_dashpot_[k] * slip_rate;
        }
        c.fx[k] = fn * nx + ft * sx;
        c.fy[k] = fn * ny + ft * sy;
        c.moment_i[k] = d.radius[i] * ft;
        c.moment_j[k] = d.radius[j] * ft;
    }
    report.yielded = yielded;
    report.softened = softened;
    report.broken_tension = broken_t;
    report.broken_shear = broken_s;
    report.reclosed = reclosed;
    report.unstable = unstable;
    report.first_broken_contact = first_broken == std::numeric_limits<std::int32_t>::max() ? -1 : first_broken;
}

void ExplicitSolver::gather() {
    Disks& d = a_.disks;
    const Contacts& c = a_.contacts;
    const std::int64_t n = std::int64_t(d.size());
#pragma omp parallel for schedule(static) num_threads(settings_.threads)
    for (std::int64_t k = 0; k < n; ++k) {
        double fx = 0.0, fy = 0.0, m = 0.0;
        for (std::int32_t a = adjacency_.offset[k]; a < adjacency_.offset[k + 1]; ++a) {
            const std::int32_t contact = adjacency_.contact[a];
            const double side = adjacency_.side[a];
            fx += side * c.fx[contact];
            fy += side * c.fy[contact];
            m += side > 0 ? c.moment_i[contact] : c.moment_j[contact];
        }
        d.fx[k] = fx;
        d.fy[k] = fy;
        d.moment[k] = m;
    }
    const WallContacts& w = a_.wall_contacts;
    for (std::size_t k = 0; k < w.size(); ++k) {
        d.fx[w.disk[k]] += w.fx[k];
        d.fy[w.disk[k]] += w.fy[k];
        d.moment[w.disk[k]] += w.moment[k];
    }
}

void ExplicitSolver::integrate(double top_velocity, double bottom_velocity) {
    Disks& d = a_.disks;
    const std::int64_t n = std::int64_t(d.size());
    const double dt = dt_, damping = settings_.local_damping;
    const bool lateral_fixed = settings_.lateral_grips_fixed;
    double moved = moved_since_search_;
#pragma omp parallel for schedule(static) num_threads(settings_.threads) reduction(max : moved)
    for (std::int64_t k = 0; k < n; ++k) {
        // Cundall's local damping: each force component reduced by a |F| against the motion
        // relative to the grips' affine field.
        const double reference_vy = bottom_velocity + (top_velocity - bottom_velocity) * reference_height_[k];
        const double fx = d.fx[k] - damping * std::abs(d.fx[k]) * sign(d.vx[k]);
        const double fy = d.fy[k] - damping * std::abs(d.fy[k]) * sign(d.vy[k] - reference_vy);
        const double m = d.moment[k] - damping * std::abs(d.moment[k]) * sign(d.omega[k]);
        const DiskRole role = d.role[k];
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
        moved = std::max(moved, std::max(std::abs(d.x[k] - x_searched_[k]), std::abs(d.y[k] - y_searched_[k])));
    }
    moved_since_search_ = moved;
    if (a_.walls.size() == 2) {
        a_.walls[0].y += bottom_velocity * dt;
        a_.walls[1].y += top_velocity * dt;
        moved_since_search_ = std::max(moved_since_search_, std::abs(a_.walls[1].y - top_wall_searched_));
    }
}

void ExplicitSolver::detect_new_contacts(StepReport& report) {
    Disks& d = a_.disks;
    Contacts& c = a_.contacts;
    const std::size_t n = d.size();
    double mean_radius = 0.0;
    for (double r : d.radius) mean_radius += r;
    mean_radius /= double(n);
    const std::size_t before = c.size();
    // Each disk moves at most one margin between searches, so pairs closer than two margins
    // can touch before the next one (twice that again covers R̄ below the mean radius).
    for (const auto& [i, j] : find_bond_pairs(d, 4.0 * detection_margin_ / mean_radius)) {
        const std::uint64_t key = pair_key(i, j, n);
        if (std::binary_search(pair_keys_.begin(), pair_keys_.end(), key)) continue;
        c.add(d, i, j, ContactMode::frictional);
    }
    for (std::size_t k = before; k < c.size(); ++k) pair_keys_.push_back(pair_key(c.i[k], c.j[k], n));
    std::sort(pair_keys_.begin(), pair_keys_.end());
    if (c.size() != before) {
        adjacency_.build(n, c);
        set_dashpots(before);
    }
    report.new_contacts = std::int32_t(c.size() - before);
    add_wall_contacts();
    if (a_.walls.size() == 2) top_wall_searched_ = a_.walls[1].y;
    x_searched_ = d.x;
    y_searched_ = d.y;
    moved_since_search_ = 0.0;
}

double ExplicitSolver::kinetic_energy() const {
    const Disks& d = a_.disks;
    double e = 0.0;
    for (std::size_t k = 0; k < d.size(); ++k) {
        const double vy = d.vy[k] - (bottom_velocity_ + (top_velocity_ - bottom_velocity_) * reference_height_[k]);
        e += 0.5 * (d.vx[k] * d.vx[k] + vy * vy) / inverse_mass_[k] + 0.5 * d.omega[k] * d.omega[k] / inverse_inertia_[k];
    }
    return e;
}

double ExplicitSolver::strain_energy() const {
    const Contacts& c = a_.contacts;
    double e = 0.0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const ContactState& s = c.state[k];
        const double volume = c.length[k] * c.length[k] * a_.thickness;  // A ℓ
        e += 0.5 * volume * (s.normal_stress * s.normal_stress / params_.normal_modulus +
                             s.tangential_stress * s.tangential_stress / params_.tangential_modulus);
    }
    return e;
}

double ExplicitSolver::unbalanced_force_ratio() const {
    const Disks& d = a_.disks;
    const Contacts& c = a_.contacts;
    double unbalanced = 0.0, contact = 0.0;
    std::size_t free_disks = 0, loaded = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
        if (d.role[k] != DiskRole::free) continue;
        unbalanced += std::hypot(d.fx[k], d.fy[k]);
        ++free_disks;
    }
    for (std::size_t k = 0; k < c.size(); ++k) {
        const double f = std::hypot(c.fx[k], c.fy[k]);
        if (f == 0.0) continue;
        contact += f;
        ++loaded;
    }
    if (free_disks == 0 || loaded == 0 || contact == 0.0) return 0.0;
    return (unbalanced / double(free_disks)) / (contact / double(loaded));
}

std::int32_t ExplicitSolver::first_non_finite_disk() const {
    const Disks& d = a_.disks;
    for (std::size_t k = 0; k < d.size(); ++k)
        if (!std::isfinite(d.x[k] + d.y[k] + d.vx[k] + d.vy[k] + d.omega[k])) return std::int32_t(k);
    return -1;
}

}  // namespace rockdem::sim
