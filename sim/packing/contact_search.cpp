#include "sim/packing/contact_search.h"

#include "sim/packing/packing.h"

#include <algorithm>
#include <cmath>

namespace rockdem::sim {

namespace {

bool in_contact(const Contacts& c, const Adjacency& adjacency, std::int32_t i, std::int32_t j) {
    for (std::int32_t k = adjacency.offset[i]; k < adjacency.offset[i + 1]; ++k) {
        const std::int32_t contact = adjacency.contact[k];
        if ((adjacency.side[k] > 0 ? c.j[contact] : c.i[contact]) == j) return true;
    }
    return false;
}

}  // namespace

ContactSearch::ContactSearch(Assembly& a) {
    const Disks& d = a.disks;
    const std::size_t n = d.size();
    double radius_sum = 0.0;
    for (double r : d.radius) radius_sum += r;
    s_.margin = 0.1 * radius_sum / double(std::max<std::size_t>(n, 1));
    s_.x_searched = d.x;
    s_.y_searched = d.y;
    s_.wall_contact_of.assign(a.walls.size() * n, -1);
    for (std::size_t c = 0; c < a.wall_contacts.size(); ++c)
        s_.wall_contact_of[a.wall_contacts.wall[c] * n + a.wall_contacts.disk[c]] = std::int32_t(c);
    add_wall_contacts(a);
    if (a.walls.size() == 2) s_.top_wall_searched = a.walls[1].y;
}

void ContactSearch::add_wall_contacts(Assembly& a) {
    const Disks& d = a.disks;
    const std::size_t n = d.size();
    for (std::size_t w = 0; w < a.walls.size(); ++w)
        for (std::size_t k = 0; k < n; ++k)
            if (s_.wall_contact_of[w * n + k] < 0 && wall_gap(d, a.walls[w], std::int32_t(k)) < 2.0 * s_.margin) {
                s_.wall_contact_of[w * n + k] = std::int32_t(a.wall_contacts.size());
                a.wall_contacts.add(d, a.walls, std::int32_t(k), std::int32_t(w));
            }
}

double ContactSearch::platen_moved(const Assembly& a) const {
    return a.walls.size() == 2 ? std::abs(a.walls[1].y - s_.top_wall_searched) : 0.0;
}

double ContactSearch::largest_move(const Assembly& a) const {
    const Disks& d = a.disks;
    double moved = platen_moved(a);
    for (std::size_t k = 0; k < d.size(); ++k)
        moved = std::max(moved, std::max(std::abs(d.x[k] - s_.x_searched[k]), std::abs(d.y[k] - s_.y_searched[k])));
    return moved;
}

std::int32_t ContactSearch::search(Assembly& a, const Adjacency& adjacency) {
    Disks& d = a.disks;
    Contacts& c = a.contacts;
    const std::size_t n = d.size();
    double mean_radius = 0.0;
    for (double r : d.radius) mean_radius += r;
    mean_radius /= double(n);
    const std::size_t before = c.size();
    // Each disk moves at most one margin between searches, so pairs closer than two margins
    // can touch before the next one (twice that again covers R̄ below the mean radius).
    for (const auto& [i, j] : find_bond_pairs(d, 4.0 * s_.margin / mean_radius)) {
        if (in_contact(c, adjacency, i, j)) continue;
        c.add(d, i, j, ContactMode::frictional);
    }
    add_wall_contacts(a);
    if (a.walls.size() == 2) s_.top_wall_searched = a.walls[1].y;
    s_.x_searched = d.x;
    s_.y_searched = d.y;
    return std::int32_t(c.size() - before);
}

}  // namespace rockdem::sim
