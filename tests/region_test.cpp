// Specimens of any shape (sim/packing/region.h): a packing cut to a region keeps no disk that
// reaches outside it, over several shapes and both lattices; a raster of a polygon gives its
// specimen within one disk; defects are named; a crack is not bonded across; the outline's
// pieces load it in equilibrium.
#include "sim/packing/region.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

using namespace rockdem::sim;

namespace {

constexpr double radius = 0.5e-3;

Specimen covering_lattice(const Region& region, Lattice lattice) {
    const Extent box = region_box(region);
    const double pitch = lattice == Lattice::hexagonal ? std::sqrt(3.0) * radius : 2.0 * radius;
    return lattice_specimen({lattice, int(std::ceil((box.right - box.left) / (2.0 * radius))) + 1,
                             int(std::ceil((box.top - box.bottom) / pitch)) + 1, radius});
}

// 64 points round each disk's circumference and its centre inside the region: independent of
// region_holds' distances.
bool wholly_inside(const Region& region, const Disks& d, std::size_t k) {
    if (!region_contains(region, d.x0[k], d.y0[k])) return false;
    for (int q = 0; q < 64; ++q) {
        const double a = 2.0 * std::numbers::pi * q / 64;
        if (!region_contains(region, d.x0[k] + 0.999 * d.radius[k] * std::cos(a), d.y0[k] + 0.999 * d.radius[k] * std::sin(a))) return false;
    }
    return true;
}

Region square_with_hole() {
    Region r;
    r.outline = {{0, 0}, {0.03, 0}, {0.03, 0.03}, {0, 0.03}};
    r.holes.push_back(circle_polygon(0.015, 0.015, 0.006));
    return r;
}

Region l_shape_with_two_holes() {
    Region r;
    r.outline = {{0, 0}, {0.04, 0}, {0.04, 0.015}, {0.015, 0.015}, {0.015, 0.04}, {0, 0.04}};
    r.holes.push_back(circle_polygon(0.0075, 0.0075, 0.003));
    r.holes.push_back({{0.025, 0.004}, {0.033, 0.004}, {0.029, 0.011}});  // a triangle
    return r;
}

Region star() {
    Region r;
    for (int k = 0; k < 10; ++k) {
        const double a = std::numbers::pi * k / 5, reach = k % 2 == 0 ? 0.02 : 0.009;
        r.outline.push_back({0.02 + reach * std::cos(a), 0.02 + reach * std::sin(a)});
    }
    return r;
}

// The region drawn as a raster of square pixels: solid where the pixel's centre is inside.
Raster rasterized(const Region& region, double pixel) {
    const Extent box = region_box(region);
    Raster m;
    m.pixel = pixel;
    m.x0 = box.left;
    m.y0 = box.bottom;
    m.columns = int(std::ceil((box.right - box.left) / pixel));
    m.rows = int(std::ceil((box.top - box.bottom) / pixel));
    m.solid.assign(std::size_t(m.columns) * std::size_t(m.rows), 0);
    for (int row = 0; row < m.rows; ++row)
        for (int c = 0; c < m.columns; ++c) {
            const double x = m.x0 + (c + 0.5) * pixel, y = m.y0 + (m.rows - 1 - row + 0.5) * pixel;
            m.solid[std::size_t(row) * std::size_t(m.columns) + std::size_t(c)] = region_contains(region, x, y);
        }
    return m;
}

double boundary_distance(const Region& region, double x, double y) {
    double d = distance_to_polygon(region.outline, x, y);
    for (const Polygon& hole : region.holes) d = std::min(d, distance_to_polygon(hole, x, y));
    return d;
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("a packing cut to a region with holes keeps no disk outside it, over several shapes and both lattices") {
    for (const Region& region : {square_with_hole(), l_shape_with_two_holes(), star()}) {
        REQUIRE(region_defect(region).empty());
        for (Lattice lattice : {Lattice::square, Lattice::hexagonal}) {
            Specimen s = covering_lattice(region, lattice);
            const std::size_t before = s.disks.size();
            const std::vector<std::int32_t> kept = cut_to_region(s, region);
            CAPTURE(region.outline.size());
            CAPTURE(int(lattice));
            REQUIRE(kept.size() == s.disks.size());
            REQUIRE(s.disks.size() > 100);
            std::size_t outside = 0;
            double solid = 0.0;
            for (std::size_t k = 0; k < s.disks.size(); ++k) {
                outside += !wholly_inside(region, s.disks, k);
                CHECK(s.disks.role[k] == DiskRole::free);
                solid += std::numbers::pi * s.disks.radius[k] * s.disks.radius[k];
            }
            CHECK(outside == 0);
            // The cut loses only a boundary layer: the disks fill the region nearly as the lattice fills the plane.
            const double fill = lattice == Lattice::hexagonal ? std::numbers::pi / std::sqrt(12.0) : std::numbers::pi / 4.0;
            CHECK(solid / region_area(region) > 0.8 * fill);
            CHECK(solid / region_area(region) < fill);
            CHECK(s.disks.size() < before);
        }
    }
}

TEST_CASE("a raster of a polygon with holes gives its specimen within one disk") {
    for (const Region& polygon : {square_with_hole(), l_shape_with_two_holes()}) {
        Region raster;
        raster.mask = rasterized(polygon, radius / 4.0);
        Specimen a = covering_lattice(polygon, Lattice::hexagonal), b = a;
        const std::vector<std::int32_t> from_polygon = cut_to_region(a, polygon), from_raster = cut_to_region(b, raster);
        std::vector<std::int32_t> differ;
        std::set_symmetric_difference(from_polygon.begin(), from_polygon.end(), from_raster.begin(), from_raster.end(), std::back_inserter(differ));
        const Specimen whole = covering_lattice(polygon, Lattice::hexagonal);
        const Extent box = region_box(polygon), packed = initial_extent(whole.disks);
        for (std::int32_t k : differ) {
            const double x = whole.disks.x0[k] + box.left - packed.left, y = whole.disks.y0[k] + box.bottom - packed.bottom;
            // A disk that one keeps and the other does not lies within a disk diameter of the boundary.
            CHECK(boundary_distance(polygon, x, y) < 2.0 * radius);
        }
        CHECK(differ.size() < from_polygon.size() / 10);
        CHECK(raster.mask->columns > 0);
    }
}

TEST_CASE("a region's defects are named: a self-intersecting outline, a hole outside, holes that overlap") {
    Region bow;
    bow.outline = {{0, 0}, {2, 2}, {2, 0}, {0, 1}};
    CHECK(region_defect(bow).find("outline: edges 0 and 2 cross") == 0);
    Region outside = square_with_hole();
    outside.holes.push_back(circle_polygon(0.05, 0.05, 0.002));
    CHECK(region_defect(outside) == "hole 1 does not lie wholly inside the outline");
    Region straddling = square_with_hole();
    straddling.holes[0] = circle_polygon(0.0, 0.015, 0.004);
    CHECK(region_defect(straddling) == "hole 0 does not lie wholly inside the outline");
    Region overlapping = square_with_hole();
    overlapping.holes.push_back(circle_polygon(0.02, 0.015, 0.003));
    CHECK(region_defect(overlapping) == "hole 1 and hole 0 overlap");
    Region few;
    few.outline = {{0, 0}, {1, 1}};
    CHECK(region_defect(few) == "outline: expected a polygon of 3 vertices at least, found 2");
    Region flat;
    flat.outline = {{0, 0}, {1, 0}, {2, 0}};
    CHECK(region_defect(flat) == "outline: the polygon encloses no area");
    Region nan;
    nan.outline = {{0, 0}, {1, 0}, {std::nan(""), 1}};
    CHECK(region_defect(nan) == "outline: vertex 2 is not finite");
}

TEST_CASE("a crack is not bonded across: exactly the lattice bonds it cuts are gone") {
    const Specimen s = lattice_specimen({Lattice::square, 20, 20, radius});
    const auto pairs = find_bond_pairs(s.disks, 0.1);
    // A vertical crack between columns 9 and 10 from the bottom to half the height: it cuts
    // the horizontal bonds of rows 0–9 there, 10 of them.
    const Polyline crack = {{20 * radius, 0.0}, {20 * radius, 19.5 * radius}};
    const auto kept = pairs_not_crossing(pairs, s.disks, {crack});
    CHECK(pairs.size() - kept.size() == 10);
    for (const auto& [i, j] : pairs)
        if (std::find(kept.begin(), kept.end(), std::make_pair(i, j)) == kept.end()) {
            CHECK(s.disks.y[std::size_t(i)] == s.disks.y[std::size_t(j)]);
            CHECK(s.disks.y[std::size_t(i)] < 19.5 * radius);
            CHECK(std::min(s.disks.x[std::size_t(i)], s.disks.x[std::size_t(j)]) < 20 * radius);
            CHECK(std::max(s.disks.x[std::size_t(i)], s.disks.x[std::size_t(j)]) > 20 * radius);
        }
}

TEST_CASE("the outline's pieces share its perimeter and sum to a closed loop: a uniform stress loads it in equilibrium") {
    for (const Region& region : {square_with_hole(), l_shape_with_two_holes(), star()}) {
        Specimen s = covering_lattice(region, Lattice::hexagonal);
        cut_to_region(s, region);
        const PerimeterShares outline = perimeter_shares(s.disks, region.outline, 2.0 * radius, true);
        double sx = 0.0, sy = 0.0, length = 0.0, perimeter = 0.0, outward = 0.0;
        for (std::size_t k = 0; k < outline.disk.size(); ++k) {
            sx += outline.nx[k];
            sy += outline.ny[k];
            length += std::hypot(outline.nx[k], outline.ny[k]);
            // Outwards: from the region's inside to the disk's side of the outline.
            const std::size_t d = std::size_t(outline.disk[k]);
            const double step = 1e-4 / std::max(std::hypot(outline.nx[k], outline.ny[k]), 1e-300);
            outward += !region_contains(region, s.disks.x0[d] + step * outline.nx[k] * 20, s.disks.y0[d] + step * outline.ny[k] * 20);
        }
        for (std::size_t k = 0; k < region.outline.size(); ++k) {
            const Point a = region.outline[k], b = region.outline[(k + 1) % region.outline.size()];
            perimeter += std::hypot(b.x - a.x, b.y - a.y);
        }
        CHECK(std::abs(sx) < 1e-12 * perimeter);
        CHECK(std::abs(sy) < 1e-12 * perimeter);
        // Straight edges give pieces of their own length; a piece round a corner is a chord, shorter.
        CHECK(length <= perimeter * (1.0 + 1e-12));
        CHECK(length > 0.95 * perimeter);  // the star: 10 sharp corners, 96.5 %
        CHECK(double(outward) > 0.95 * double(outline.disk.size()));
        // Every disk is of the outer layer (its surface within the reach of the outline), none from deep inside.
        for (std::int32_t d : outline.disk) CHECK(distance_to_polygon(region.outline, s.disks.x0[std::size_t(d)], s.disks.y0[std::size_t(d)]) <= 3.0 * radius);
    }
}
