// New contacts during a run (sim/packing/contact_search.h): the margin, the pairs and platen
// contacts a search adds (once each), the moves that make a search due, and a search resumed
// from its SearchState that carries on as the one never stopped.
#include "sim/packing/contact_search.h"

#include <doctest/doctest.h>

#include <vector>

using namespace rockdem::sim;

namespace {

// Four disks of R = 1 in a row: 0–1 bonded, gap 0.3 between 1 and 2, 0.45 between 2 and 3; a bottom
// platen 0.15 under them all, a top one 2 above them.
Assembly row_of_disks() {
    Assembly a;
    for (double x : {0.0, 2.0, 4.3, 6.75}) a.disks.add(x, 0.0, 1.0);
    a.contacts.add(a.disks, 0, 1, ContactMode::bonded);
    a.walls = {Wall{-1.15, -1.15, 1.0}, Wall{3.0, 3.0, -1.0}};
    return a;
}

std::int32_t search(ContactSearch& search, Assembly& a) {
    Adjacency adjacency;
    adjacency.build(a.disks.size(), a.contacts);
    return search.search(a, adjacency);
}

}  // namespace

TEST_SUITE_BEGIN("unit");

// The margin is 0.1 × the mean radius; disks within 2 margins of a platen get their wall contact at once.
TEST_CASE("construction: margin, searched positions and the first disk-wall contacts") {
    Assembly a = row_of_disks();
    a.disks.radius[3] = 0.5;  // mean radius 0.875, reach 2 × 0.0875: disks 0–2 (gap 0.15) in it, disk 3 (0.65) not
    const ContactSearch s(a);
    CHECK(s.margin() == doctest::Approx(0.0875));
    CHECK(s.x_searched() == a.disks.x);
    CHECK(s.y_searched() == a.disks.y);
    CHECK(a.wall_contacts.size() == 3);
    CHECK(a.wall_contacts.disk == std::vector<std::int32_t>{0, 1, 2});
    CHECK(s.state().wall_contact_of == std::vector<std::int32_t>{0, 1, 2, -1, -1, -1, -1, -1});
    CHECK(a.wall_contacts.rest_gap[0] == doctest::Approx(0.15));
    CHECK_FALSE(a.wall_contacts.state[0].in_touch);
}

// Gap 0.3 < 4 margins (equal disks): one new untouched frictional contact, after the old; bonded 0–1 not again, 0.45 not yet.
TEST_CASE("search adds each pair within reach once, as an untouched frictional contact") {
    Assembly a = row_of_disks();
    ContactSearch s(a);
    REQUIRE(search(s, a) == 1);
    REQUIRE(a.contacts.size() == 2);
    CHECK(a.contacts.i[1] == 1);
    CHECK(a.contacts.j[1] == 2);
    CHECK(a.contacts.state[1].mode == ContactMode::frictional);
    CHECK_FALSE(a.contacts.state[1].in_touch);
    CHECK(a.contacts.rest_distance[1] == doctest::Approx(2.3));
    CHECK(a.contacts.length[1] == doctest::Approx(1.0));
    CHECK(search(s, a) == 0);
    a.disks.x[3] -= 0.1;  // gap 0.35: now within reach
    CHECK(search(s, a) == 1);
    CHECK(a.contacts.j.back() == 3);
    CHECK(a.wall_contacts.size() == 4);
}

// A search is due after a margin's move (largest per-axis disk or top-platen move), which a search resets; new platen contacts once.
TEST_CASE("largest_move and platen_moved measure from the last search") {
    Assembly a = row_of_disks();
    ContactSearch s(a);
    a.disks.x[2] += 0.05;
    a.disks.y[2] -= 0.08;
    CHECK(s.largest_move(a) == doctest::Approx(0.08));
    CHECK(s.platen_moved(a) == 0.0);
    a.walls[1].y = 1.1;  // top platen 0.1 above the disks
    CHECK(s.platen_moved(a) == doctest::Approx(1.9));
    CHECK(s.largest_move(a) == doctest::Approx(1.9));
    search(s, a);
    CHECK(s.largest_move(a) == 0.0);
    CHECK(s.platen_moved(a) == 0.0);
    CHECK(a.wall_contacts.size() == 8);
    CHECK(s.state().wall_contact_of[1 * 4 + 2] == 6);
    search(s, a);
    CHECK(a.wall_contacts.size() == 8);
}

// A run resumed from a checkpoint holds the search's state: continuing from it adds what the original adds.
TEST_CASE("a search resumed from its SearchState finds what the original finds") {
    Assembly a = row_of_disks();
    ContactSearch original(a);
    search(original, a);
    Assembly b = a;
    ContactSearch resumed(original.state());
    for (Assembly* x : {&a, &b}) {
        x->disks.x[3] -= 0.1;
        x->walls[1].y = 1.1;
    }
    CHECK(resumed.largest_move(b) == original.largest_move(a));
    CHECK(search(resumed, b) == search(original, a));
    CHECK(b.contacts.i == a.contacts.i);
    CHECK(b.contacts.j == a.contacts.j);
    CHECK(b.wall_contacts.disk == a.wall_contacts.disk);
    CHECK(resumed.state().wall_contact_of == original.state().wall_contact_of);
    CHECK(resumed.state().x_searched == original.state().x_searched);
}

TEST_SUITE_END();
