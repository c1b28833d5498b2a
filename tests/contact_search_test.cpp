// New contacts during a run (sim/packing/contact_search.h): the margin, the pairs and platen
// contacts a search adds (once each), the moves that make a search due, and a search resumed
// from its SearchState that carries on as the one never stopped.
#include "sim/packing/contact_search.h"

#include <doctest/doctest.h>

#include <vector>

using namespace rockdem::sim;

namespace {

// Four disks of R = 1 in a row: 0–1 bonded, gap 0.3 between 1 and 2, 0.45 between 2 and 3; a bottom
// platen 0.15 under them all, a top one 2 above them. `last_radius` is disk 3's.
Assembly row_of_disks(double last_radius = 1.0) {
    Disks disks;
    for (double x : {0.0, 2.0, 4.3}) disks.add(x, 0.0, 1.0);
    disks.add(6.75, 0.0, last_radius);
    Assembly a;
    a.set_disks(std::move(disks), 1.0, 1.0);
    a.add_bond(0, 1);
    a.add_wall(-1.15, 1.0);
    a.add_wall(3.0, -1.0);
    return a;
}

std::int32_t search(SearchState& search, Assembly& a) {
    Adjacency adjacency;
    adjacency.build(a.size(), a.state.contacts);
    return search_contacts(search, a.model, a.state, adjacency);
}

}  // namespace

TEST_SUITE_BEGIN("unit");

// The margin is 0.1 × the mean radius; disks within 2 margins of a platen get their wall contact at once.
TEST_CASE("start_search: margin, searched positions and the first disk-wall contacts") {
    Assembly a = row_of_disks(0.5);  // mean radius 0.875, reach 2 × 0.0875: disks 0–2 (gap 0.15) in it, disk 3 (0.65) not
    const SearchState s = start_search(a.model, a.state);
    CHECK(s.margin == doctest::Approx(0.0875));
    CHECK(s.x_searched == a.state.disks.x);
    CHECK(s.y_searched == a.state.disks.y);
    CHECK(a.state.wall_contacts.size() == 3);
    CHECK(a.state.wall_contacts.disk == std::vector<std::int32_t>{0, 1, 2});
    CHECK(s.wall_contact_of == std::vector<std::int32_t>{0, 1, 2, -1, -1, -1, -1, -1});
    CHECK(a.state.wall_contacts.rest_gap[0] == doctest::Approx(0.15));
    CHECK_FALSE(a.state.wall_contacts.state[0].in_touch);
}

// Gap 0.3 < 4 margins (equal disks): one new untouched frictional contact, after the old; bonded 0–1 not again, 0.45 not yet.
// The start adds it already: a pair that closed before the first search was found deep in overlap.
TEST_CASE("search adds each pair within reach once, as an untouched frictional contact, from the start on") {
    Assembly a = row_of_disks();
    REQUIRE(a.state.contacts.size() == 1);
    SearchState s = start_search(a.model, a.state);
    REQUIRE(a.state.contacts.size() == 2);
    CHECK(a.state.contacts.i[1] == 1);
    CHECK(a.state.contacts.j[1] == 2);
    CHECK(a.state.contacts.state[1].mode == ContactMode::frictional);
    CHECK_FALSE(a.state.contacts.state[1].in_touch);
    CHECK(a.state.contacts.rest_distance[1] == doctest::Approx(2.3));
    CHECK(a.state.contacts.length[1] == doctest::Approx(1.0));
    CHECK(search(s, a) == 0);
    a.state.disks.x[3] -= 0.1;  // gap 0.35: now within reach
    CHECK(search(s, a) == 1);
    CHECK(a.state.contacts.j.back() == 3);
    CHECK(a.state.wall_contacts.size() == 4);
}

// A search is due after a margin's move (largest per-axis disk or top-platen move), which a search resets; new platen contacts once.
TEST_CASE("largest_move and platen_moved measure from the last search") {
    Assembly a = row_of_disks();
    SearchState s = start_search(a.model, a.state);
    a.state.disks.x[2] += 0.05;
    a.state.disks.y[2] -= 0.08;
    CHECK(largest_move(s, a.state) == doctest::Approx(0.08));
    CHECK(platen_moved(s, a.state) == 0.0);
    a.state.wall_y[1] = 1.1;  // top platen 0.1 above the disks
    CHECK(platen_moved(s, a.state) == doctest::Approx(1.9));
    CHECK(largest_move(s, a.state) == doctest::Approx(1.9));
    search(s, a);
    CHECK(largest_move(s, a.state) == 0.0);
    CHECK(platen_moved(s, a.state) == 0.0);
    CHECK(a.state.wall_contacts.size() == 8);
    CHECK(s.wall_contact_of[1 * 4 + 2] == 6);
    search(s, a);
    CHECK(a.state.wall_contacts.size() == 8);
}

// A run resumed from a checkpoint holds the search's state: continuing from a copy adds what the original adds.
TEST_CASE("a search resumed from a copy of its SearchState finds what the original finds") {
    Assembly a = row_of_disks();
    SearchState original = start_search(a.model, a.state);
    search(original, a);
    Assembly b = a;
    SearchState resumed = original;
    for (Assembly* x : {&a, &b}) {
        x->state.disks.x[3] -= 0.1;
        x->state.wall_y[1] = 1.1;
    }
    CHECK(largest_move(resumed, b.state) == largest_move(original, a.state));
    CHECK(search(resumed, b) == search(original, a));
    CHECK(b.state.contacts.i == a.state.contacts.i);
    CHECK(b.state.contacts.j == a.state.contacts.j);
    CHECK(b.state.wall_contacts.disk == a.state.wall_contacts.disk);
    CHECK(resumed.wall_contact_of == original.wall_contact_of);
    CHECK(resumed.x_searched == original.x_searched);
}

TEST_SUITE_END();
