// Specimen generators (sim/packing/packing.h): the square and hexagonal lattices have exact
// positions, sizes, porosities and bond counts; a perturbation moves only free disks, within
// its bounds and the same way whichever disks it picks; the cell search finds what a search
// of every pair finds.
#include "sim/packing/packing.h"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

using namespace rockdem::sim;

namespace {

using Pairs = std::vector<std::pair<std::int32_t, std::int32_t>>;

Pairs every_pair(const Disks& d, double tolerance) {
    Pairs pairs;
    for (std::int32_t i = 0; i < std::int32_t(d.size()); ++i)
        for (std::int32_t j = i + 1; j < std::int32_t(d.size()); ++j) {
            const double ra = d.radius[i], rb = d.radius[j];
            if (std::hypot(d.x[j] - d.x[i], d.y[j] - d.y[i]) - ra - rb < tolerance * 2.0 * ra * rb / (ra + rb)) pairs.emplace_back(i, j);
        }
    return pairs;
}

}  // namespace

TEST_SUITE_BEGIN("unit");

// C × R square lattice: exact places, roles, L, H, porosity 1 − π/4 and 2CR − C − R bonds (no diagonals).
TEST_CASE("square lattice: positions, grips, size, porosity and bonds are exact") {
    const LatticeSpec spec{Lattice::square, 7, 5, 0.5e-3};
    const Specimen s = lattice_specimen(spec);
    REQUIRE(s.disks.size() == 35);
    CHECK(s.disks.x[8] == doctest::Approx(0.5e-3 + 1e-3));  // column 1, row 1
    CHECK(s.disks.y[8] == doctest::Approx(0.5e-3 + 1e-3));
    CHECK(s.row[8] == 1);
    CHECK(s.disks.role[3] == DiskRole::bottom_grip);
    CHECK(s.disks.role[17] == DiskRole::free);
    CHECK(s.disks.role[34] == DiskRole::top_grip);
    CHECK(s.width == doctest::Approx(7e-3));
    CHECK(s.height == doctest::Approx(4e-3));
    CHECK(s.box_height == doctest::Approx(5e-3));
    CHECK(porosity(s) == doctest::Approx(1.0 - std::numbers::pi / 4.0));
    CHECK(find_bond_pairs(s.disks, 0.1).size() == std::size_t(2 * 7 * 5 - 7 - 5));
}

// Hexagonal: odd rows shifted by R, pitch √3 R; each pair of rows has 2C − 1 bonds besides the (C − 1) R in rows.
TEST_CASE("hexagonal lattice: shifted rows, row pitch and bond count") {
    const int c = 6, r = 5;
    const Specimen s = lattice_specimen({Lattice::hexagonal, c, r, 1.0});
    CHECK(s.disks.x[c] == doctest::Approx(2.0));  // first disk of row 1
    CHECK(s.disks.y[c] == doctest::Approx(1.0 + std::sqrt(3.0)));
    CHECK(s.height == doctest::Approx(std::sqrt(3.0) * (r - 1)));
    CHECK(porosity(s) == doctest::Approx(1.0 - std::numbers::pi * r / (2.0 * (std::sqrt(3.0) * (r - 1) + 2.0))));
    CHECK(find_bond_pairs(s.disks, 0.1).size() == std::size_t((c - 1) * r + (2 * c - 1) * (r - 1)));
}

// The threshold is tolerance × R̄ with R̄ = 2 R_i R_j/(R_i + R_j) (here 1.5); unplaced disks pair with nothing.
TEST_CASE("find_bond_pairs: the gap threshold uses the harmonic radius; NaN disks are skipped") {
    Disks d;
    d.add(0.0, 0.0, 1.0);
    d.add(4.14, 0.0, 3.0);    // gap 0.14 < 0.15
    d.add(-4.16, 0.0, 3.0);   // gap 0.16 > 0.15
    d.add(NAN, 0.0, 1.0);
    CHECK(find_bond_pairs(d, 0.1) == Pairs{{0, 1}});
    CHECK(find_bond_pairs(Disks{}, 0.1).empty());
}

// The grid search must agree with the brute force, pair for pair in ascending order, on an irregular packing.
TEST_CASE("find_bond_pairs equals a search of every pair on a perturbed packing") {
    Specimen s = lattice_specimen({Lattice::hexagonal, 12, 10, 1.0});
    perturb(s, {0.2, 1.0, 0.25, 7});
    for (double tolerance : {0.0, 0.1, 0.5}) CHECK(find_bond_pairs(s.disks, tolerance) == every_pair(s.disks, tolerance));
}

// Grips stay put; free disks move at most amplitude × R per axis, x0 follows; one disk's draw does not depend on another's fate.
TEST_CASE("perturb: bounds, grips untouched, and the same offsets whatever the fraction") {
    const Specimen base = lattice_specimen({Lattice::square, 8, 6, 1.0});
    Specimen all = base, half = base;
    perturb(all, {0.3, 1.0, 0.2, 42});
    perturb(half, {0.3, 0.5, 0.2, 42});
    std::size_t moved = 0;
    for (std::size_t k = 0; k < base.disks.size(); ++k) {
        const bool free = base.disks.role[k] == DiskRole::free;
        CHECK(std::abs(all.disks.x[k] - base.disks.x[k]) <= 0.3 + 1e-12);
        CHECK(std::abs(all.disks.y[k] - base.disks.y[k]) <= 0.3 + 1e-12);
        CHECK(std::abs(all.disks.radius[k] - 1.0) <= 0.2 + 1e-12);
        CHECK(all.disks.x0[k] == all.disks.x[k]);
        if (!free) {
            CHECK(all.disks.x[k] == base.disks.x[k]);
        }
        if (half.disks.x[k] != base.disks.x[k]) {
            ++moved;
            CHECK(half.disks.x[k] == all.disks.x[k]);
            CHECK(half.disks.radius[k] == all.disks.radius[k]);
        }
    }
    CHECK(moved > 0);
    CHECK(moved < 8 * 4);  // about half of the 32 free disks
}

// 10 × 10 lattice of R = 1 in a disc of diameter 20: centres (odd a, b) from the middle with a² + b² ≤ 81, 15 a quadrant.
TEST_CASE("cut_disc keeps the 60 disks wholly inside the circle, all free") {
    Specimen s = lattice_specimen({Lattice::square, 10, 10, 1.0});
    cut_disc(s, 20.0);
    CHECK(s.disks.size() == 60);
    CHECK(s.row.size() == 60);
    for (std::size_t k = 0; k < s.disks.size(); ++k) {
        CHECK(std::hypot(s.disks.x[k] - 10.0, s.disks.y[k] - 10.0) + 1.0 <= 10.0);
        CHECK(s.disks.role[k] == DiskRole::free);
    }
}

TEST_SUITE_END();
