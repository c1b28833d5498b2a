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

void add_wall_contacts(SearchState& s, const Model& model, AssemblyState& state) {
    const std::size_t n = model.disks.size();
    for (std::size_t w = 0; w < model.walls.size(); ++w)
        for (std::size_t k = 0; k < n; ++k)
            if (s.wall_contact_of[w * n + k] < 0 &&
                wall_gap(model.disks, state.disks, model.walls[w], state.wall_y[w], std::int32_t(k)) < 2.0 * s.margin) {
                s.wall_contact_of[w * n + k] = std::int32_t(state.wall_contacts.size());
                state.wall_contacts.add(model.disks, state.disks, model.walls, state.wall_y, std::int32_t(k), std::int32_t(w));
            }
}

// Each disk moves at most one margin between searches, so pairs closer than two margins can
// touch before the next one (twice that again covers R̄ below the mean radius).
void add_pair_contacts(const SearchState& s, const Model& model, AssemblyState& state, const Adjacency& adjacency) {
    const DiskMotion& d = state.disks;
    Contacts& c = state.contacts;
    double mean_radius = 0.0;
    for (double r : model.disks.radius) mean_radius += r;
    mean_radius /= double(d.size());
    for (const auto& [i, j] : find_bond_pairs(model.disks, d, 4.0 * s.margin / mean_radius)) {
        if (in_contact(c, adjacency, i, j)) continue;
        c.add(model.disks, d, i, j, ContactMode::frictional);
    }
}

}  // namespace

SearchState start_search(const Model& model, AssemblyState& state) {
    const std::size_t n = model.disks.size();
    SearchState s;
    double radius_sum = 0.0;
    for (double r : model.disks.radius) radius_sum += r;
    s.margin = 0.1 * radius_sum / double(std::max<std::size_t>(n, 1));
    s.x_searched = state.disks.x;
    s.y_searched = state.disks.y;
    s.wall_contact_of.assign(model.walls.size() * n, -1);
    for (std::size_t c = 0; c < state.wall_contacts.size(); ++c)
        s.wall_contact_of[state.wall_contacts.wall[c] * n + state.wall_contacts.disk[c]] = std::int32_t(c);
    // The pairs within reach from the start, as every search after adds them: a packing whose
    // neighbours are not all bonded (a genesis packing's, bonded only where they touch) had its
    // closing pairs found only at the first search, deep in overlap (the parallel bond's linear
    // contacts then pushed at once: 454 found at 0.15 % strain in a Lac du Bonnet compression).
    if (n > 0) {
        Adjacency adjacency;
        adjacency.build(n, state.contacts);
        add_pair_contacts(s, model, state, adjacency);
    }
    add_wall_contacts(s, model, state);
    if (state.wall_y.size() == 2) s.top_wall_searched = state.wall_y[1];
    return s;
}

double platen_moved(const SearchState& s, const AssemblyState& state) {
    return state.wall_y.size() == 2 ? std::abs(state.wall_y[1] - s.top_wall_searched) : 0.0;
}

double largest_move(const SearchState& s, const AssemblyState& state) {
    const DiskMotion& d = state.disks;
    double moved = platen_moved(s, state);
    for (std::size_t k = 0; k < d.size(); ++k)
        moved = std::max(moved, std::max(std::abs(d.x[k] - s.x_searched[k]), std::abs(d.y[k] - s.y_searched[k])));
    return moved;
}

std::int32_t search_contacts(SearchState& s, const Model& model, AssemblyState& state, const Adjacency& adjacency) {
    const DiskMotion& d = state.disks;
    Contacts& c = state.contacts;
    const std::size_t before = c.size();
    add_pair_contacts(s, model, state, adjacency);
    add_wall_contacts(s, model, state);
    if (state.wall_y.size() == 2) s.top_wall_searched = state.wall_y[1];
    s.x_searched = d.x;
    s.y_searched = d.y;
    return std::int32_t(c.size() - before);
}

}  // namespace rockdem::sim
