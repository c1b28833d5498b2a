#include "sim/model/assembly.h"

#include "sim/support/checks.h"

#include "sim/support/parallel.h"
#include "sim/support/serialize.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rockdem::sim {

void Disks::add(double px, double py, double r, DiskRole disk_role) {
    for_each_motion_field([](std::vector<double>& field) { field.push_back(0.0); }, static_cast<DiskMotion&>(*this));
    x.back() = px;
    y.back() = py;
    x0.push_back(px);
    y0.push_back(py);
    radius.push_back(r);
    mass.push_back(0.0);
    inertia.push_back(0.0);
    role.push_back(disk_role);
}

void DiskModel::set_mass(double density, double thickness) {
    for (std::size_t k = 0; k < size(); ++k) {
        mass[k] = density * std::numbers::pi * radius[k] * radius[k] * thickness;
        inertia[k] = 0.5 * mass[k] * radius[k] * radius[k];
    }
}

void DiskMotion::stop() {
    std::fill(vx.begin(), vx.end(), 0.0);
    std::fill(vy.begin(), vy.end(), 0.0);
    std::fill(omega.begin(), omega.end(), 0.0);
}

void Assembly::set_disks(Disks disks, double density, double thickness) {
    model.disks = std::move(static_cast<DiskModel&>(disks));
    state.disks = std::move(static_cast<DiskMotion&>(disks));
    model.thickness = thickness;
    model.disks.set_mass(density, thickness);
}

void Assembly::add_wall(double y, double facing) {
    model.walls.push_back({y, facing});
    state.wall_y.push_back(y);
}

void Contacts::add(const DiskModel& model, const DiskMotion& motion, std::int32_t a, std::int32_t b, ContactMode mode) {
    i.push_back(a);
    j.push_back(b);
    length.push_back(0.0);
    rest_distance.push_back(0.0);
    ContactState s;
    s.mode = mode;
    state.push_back(s);
    fx.push_back(0.0);
    fy.push_back(0.0);
    moment_i.push_back(0.0);
    moment_j.push_back(0.0);
    set_rest(size() - 1, model, motion.x, motion.y);
}

void Contacts::set_rest(std::size_t k, const DiskModel& model, const std::vector<double>& x, const std::vector<double>& y) {
    const std::int32_t a = i[k], b = j[k];
    const double ra = model.radius[a], rb = model.radius[b];
    const double d = std::hypot(x[b] - x[a], y[b] - y[a]);
    length[k] = 2.0 * ra * rb / (ra + rb);
    rest_distance[k] = d;
    ContactState& s = state[k];
    // A bond made across an overlap (a perturbed packing) is at rest there: once broken, the
    // pair touches at that distance instead of springing apart with the locked-in overlap's
    // force (measured: a 440 MPa spike in a 5 × 10 irregular packing when such a bond broke).
    s.initial_gap_strain = (s.mode == ContactMode::bonded ? std::max(0.0, d - ra - rb) : d - ra - rb) / length[k];
    s.in_touch = s.mode == ContactMode::bonded || d < ra + rb;
}

double wall_gap(const DiskModel& model, const DiskMotion& motion, const Wall& wall, double wall_y, std::int32_t d) {
    return (motion.y[d] - wall_y) * wall.facing - model.radius[d];
}

void WallContacts::add(const DiskModel& model, const DiskMotion& motion, const std::vector<Wall>& walls,
                       const std::vector<double>& wall_y, std::int32_t d, std::int32_t w) {
    disk.push_back(d);
    wall.push_back(w);
    length.push_back(model.radius[d]);
    rest_gap.push_back(0.0);
    ContactState s;
    s.mode = ContactMode::frictional;
    state.push_back(s);
    fx.push_back(0.0);
    fy.push_back(0.0);
    moment.push_back(0.0);
    set_rest(size() - 1, model, motion.y, wall_y[w], walls[w].facing);
}

void WallContacts::set_rest(std::size_t k, const DiskModel& model, const std::vector<double>& y, double wall_y, double facing) {
    const std::int32_t d = disk[k];
    const double gap = (y[d] - wall_y) * facing - model.radius[d];
    rest_gap[k] = gap;
    state[k].initial_gap_strain = gap / model.radius[d];
    state[k].in_touch = gap < 0.0;
}

void Adjacency::build(std::size_t disk_count, const Contacts& contacts) {
    offset.assign(disk_count + 1, 0);
    for (std::size_t c = 0; c < contacts.size(); ++c) {
        ROCKDEM_CHECK(0 <= contacts.i[c] && contacts.i[c] < contacts.j[c] && std::size_t(contacts.j[c]) < disk_count,
                      "a contact joins two disks of the assembly, i < j");
        ++offset[contacts.i[c] + 1];
        ++offset[contacts.j[c] + 1];
    }
    for (std::size_t k = 0; k < disk_count; ++k) offset[k + 1] += offset[k];
    contact.assign(offset.back(), 0);
    side.assign(offset.back(), 0);
    std::vector<std::int32_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t c = 0; c < contacts.size(); ++c) {  // ascending c: a fixed order per disk
        contact[fill[contacts.i[c]]] = std::int32_t(c);
        side[fill[contacts.i[c]]++] = 1;
        contact[fill[contacts.j[c]]] = std::int32_t(c);
        side[fill[contacts.j[c]]++] = -1;
    }
}

double coordination_number(const AssemblyState& a) {
    if (a.disks.size() == 0) return 0.0;
    std::size_t active = 0;
    for (const ContactState& s : a.contacts.state)
        if (is_bonded(s.mode) || s.in_touch) ++active;
    return 2.0 * double(active) / double(a.disks.size());
}

void gather_contact_forces(AssemblyState& a, const Adjacency& adjacency, int threads) {
    DiskMotion& d = a.disks;
    const Contacts& c = a.contacts;
    const std::int64_t n = std::int64_t(d.size());
    parallel_for(n, threads, [&](std::int64_t first, std::int64_t last) {
        for (std::int64_t k = first; k < last; ++k) {
            double fx = 0.0, fy = 0.0, m = 0.0;
            for (std::int32_t e = adjacency.offset[k]; e < adjacency.offset[k + 1]; ++e) {
                const std::int32_t contact = adjacency.contact[e];
                const double side = adjacency.side[e];
                fx += side * c.fx[contact];
                fy += side * c.fy[contact];
                m += side > 0 ? c.moment_i[contact] : c.moment_j[contact];
            }
            d.fx[k] = fx;
            d.fy[k] = fy;
            d.moment[k] = m;
        }
    });
    const WallContacts& w = a.wall_contacts;
    for (std::size_t k = 0; k < w.size(); ++k) {
        d.fx[w.disk[k]] += w.fx[k];
        d.fy[w.disk[k]] += w.fy[k];
        d.moment[w.disk[k]] += w.moment[k];
    }
}

double platen_force(const AssemblyState& a, std::size_t wall) {
    const WallContacts& c = a.wall_contacts;
    double f = 0.0;
    for (std::size_t k = 0; k < c.size(); ++k)
        if (std::size_t(c.wall[k]) == wall) f -= c.fy[k];
    return f;
}

Extent initial_extent(const DiskModel& d) {
    Extent e{1e300, -1e300, 1e300, -1e300};
    for (std::size_t k = 0; k < d.size(); ++k) {
        e.left = std::min(e.left, d.x0[k] - d.radius[k]);
        e.right = std::max(e.right, d.x0[k] + d.radius[k]);
        e.bottom = std::min(e.bottom, d.y0[k] - d.radius[k]);
        e.top = std::max(e.top, d.y0[k] + d.radius[k]);
    }
    return e;
}

AverageStress average_stress(const Model& m, const AssemblyState& a, double cx, double cy, double radius) {
    const DiskMotion& d = a.disks;
    const Contacts& c = a.contacts;
    AverageStress s;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const std::int32_t i = c.i[k], j = c.j[k];
        if (std::hypot(0.5 * (d.x[i] + d.x[j]) - cx, 0.5 * (d.y[i] + d.y[j]) - cy) > radius) continue;
        const double lx = d.x[j] - d.x[i], ly = d.y[j] - d.y[i];
        s.xx += c.fx[k] * lx;
        s.yy += c.fy[k] * ly;
        s.xy += 0.5 * (c.fx[k] * ly + c.fy[k] * lx);
        ++s.contacts;
    }
    const double volume = std::numbers::pi * radius * radius * m.thickness;
    s.xx /= volume;
    s.yy /= volume;
    s.xy /= volume;
    return s;
}

double strain_energy(const Model& m, const AssemblyState& a, const ContactParams& params) {
    const Contacts& c = a.contacts;
    double e = 0.0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const ContactState& s = c.state[k];
        const double volume = c.length[k] * c.length[k] * m.thickness;  // A ℓ
        e += 0.5 * volume * (s.normal_stress * s.normal_stress / params.normal_modulus +
                             s.tangential_stress * s.tangential_stress / params.tangential_modulus);
    }
    return e;
}

double unbalanced_force_ratio(const Model& m, const AssemblyState& a, const std::vector<double>* external_fx,
                              const std::vector<double>* external_fy) {
    const DiskMotion& d = a.disks;
    const Contacts& c = a.contacts;
    double unbalanced = 0.0, contact = 0.0;
    std::size_t free_disks = 0, loaded = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
        if (m.disks.role[k] != DiskRole::free) continue;
        unbalanced += std::hypot(external_fx ? d.fx[k] + (*external_fx)[k] : d.fx[k], external_fy ? d.fy[k] + (*external_fy)[k] : d.fy[k]);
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

std::int32_t first_non_finite_disk(const DiskMotion& d) {
    for (std::size_t k = 0; k < d.size(); ++k)
        if (!std::isfinite(d.x[k] + d.y[k] + d.theta[k] + d.vx[k] + d.vy[k] + d.omega[k])) return std::int32_t(k);
    return -1;
}

void ViewState::capture(const AssemblyState& a, bool velocities) {
    const DiskMotion& d = a.disks;
    disks.x = d.x;
    disks.y = d.y;
    disks.theta = d.theta;
    if (velocities) {
        disks.vx = d.vx;
        disks.vy = d.vy;
        disks.omega = d.omega;
    }
    contacts.resize(a.contacts.size());
    for (std::size_t k = 0; k < contacts.size(); ++k) contacts[k] = shown_of(a.contacts.state[k]);
    contact_fx = a.contacts.fx;
    contact_fy = a.contacts.fy;
    wall_y = a.wall_y;
    wall_contacts = a.wall_contacts;
}

void check_state_fits(const Model& model, const AssemblyState& s) {
    for_each_motion_field([&](const std::vector<double>& field) {
        if (field.size() != model.disks.size())
            throw std::invalid_argument("the saved state has " + std::to_string(field.size()) + " disks, the assembly " +
                                        std::to_string(model.disks.size()));
    }, s.disks);
    if (s.wall_y.size() != model.walls.size())
        throw std::invalid_argument("the saved state has " + std::to_string(s.wall_y.size()) + " platens, the assembly " +
                                    std::to_string(model.walls.size()));
}

std::uint64_t model_fingerprint(const Model& m) {
    const DiskModel& d = m.disks;
    ByteWriter model;
    for (const std::vector<double>* v : {&d.radius, &d.mass, &d.inertia, &d.x0, &d.y0}) model.put(*v);
    model.put(d.role);
    model.put(m.thickness);
    for (const Wall& w : m.walls) {
        model.put(w.y0);
        model.put(w.facing);
    }
    return fnv1a(model.bytes());
}

void make_bond_sections(const ContactChoice& law, const Model& model, Contacts& c, std::vector<BondSection>& sections, std::size_t from) {
    const DiskModel& md = model.disks;
    sections.resize(c.size());
    const std::size_t held = c.bond_state.size();  // a resumed run holds the states already
    c.bond_state.resize(c.size());
    for (std::size_t k = from; k < c.size(); ++k) {
        const auto [tensile, shear] = bond_strengths(law, k);
        sections[k] = bond_section(law.parallel_bond, md.radius[c.i[k]], md.radius[c.j[k]], model.thickness, tensile, shear);
        if (k >= held) c.bond_state[k].mode = c.state[k].mode;
    }
}

}  // namespace rockdem::sim
