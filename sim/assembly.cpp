#include "assembly.h"

#include <cmath>
#include <numbers>

namespace rockdem::sim {

void Disks::add(double px, double py, double r, DiskRole disk_role) {
    x.push_back(px);
    y.push_back(py);
    x0.push_back(px);
    y0.push_back(py);
    theta.push_back(0.0);
    vx.push_back(0.0);
    vy.push_back(0.0);
    omega.push_back(0.0);
    fx.push_back(0.0);
    fy.push_back(0.0);
    moment.push_back(0.0);
    radius.push_back(r);
    mass.push_back(0.0);
    inertia.push_back(0.0);
    role.push_back(disk_role);
}

void Disks::set_mass(double density, double thickness) {
    for (std::size_t k = 0; k < size(); ++k) {
        mass[k] = density * std::numbers::pi * radius[k] * radius[k] * thickness;
        inertia[k] = 0.5 * mass[k] * radius[k] * radius[k];
    }
}

void Contacts::add(const Disks& disks, std::int32_t a, std::int32_t b, ContactMode mode) {
    const double ra = disks.radius[a], rb = disks.radius[b];
    const double d = std::hypot(disks.x[b] - disks.x[a], disks.y[b] - disks.y[a]);
    const double harmonic = 2.0 * ra * rb / (ra + rb);
    i.push_back(a);
    j.push_back(b);
    length.push_back(harmonic);
    rest_distance.push_back(d);
    ContactState s;
    s.mode = mode;
    s.initial_gap_strain = (d - ra - rb) / harmonic;
    s.in_touch = mode == ContactMode::bonded || d < ra + rb;
    state.push_back(s);
    fx.push_back(0.0);
    fy.push_back(0.0);
    moment_i.push_back(0.0);
    moment_j.push_back(0.0);
}

double wall_gap(const Disks& disks, const Wall& wall, std::int32_t d) {
    return (disks.y[d] - wall.y) * wall.facing - disks.radius[d];
}

void WallContacts::add(const Disks& disks, const std::vector<Wall>& walls, std::int32_t d, std::int32_t w) {
    const double gap = wall_gap(disks, walls[w], d);
    disk.push_back(d);
    wall.push_back(w);
    length.push_back(disks.radius[d]);
    rest_gap.push_back(gap);
    ContactState s;
    s.mode = ContactMode::frictional;
    s.initial_gap_strain = gap / disks.radius[d];
    s.in_touch = gap < 0.0;
    state.push_back(s);
    fx.push_back(0.0);
    fy.push_back(0.0);
    moment.push_back(0.0);
}

void Adjacency::build(std::size_t disk_count, const Contacts& contacts) {
    offset.assign(disk_count + 1, 0);
    for (std::size_t c = 0; c < contacts.size(); ++c) {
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

double coordination_number(const Assembly& a) {
    if (a.disks.size() == 0) return 0.0;
    std::size_t active = 0;
    for (const ContactState& s : a.contacts.state)
        if (is_bonded(s.mode) || s.in_touch) ++active;
    return 2.0 * double(active) / double(a.disks.size());
}

}  // namespace rockdem::sim
