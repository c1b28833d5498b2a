// Specimens of any shape (issue 45): a region as an outline polygon with holes, or as a
// black-and-white raster (a mask); a packing cut to the disks the region holds wholly; notches
// and pre-existing cracks as polylines whose crossing pairs are not bonded; groups of disks
// named by a polygon (to load, fix or servo) and the disks along the outline with their share
// of it (to load the outline with a stress).
#pragma once

#include "sim/model/assembly.h"
#include "sim/packing/packing.h"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rockdem::sim {

struct Point {
    double x = 0.0, y = 0.0;  // m
};
using Polyline = std::vector<Point>;  // open: a notch or a crack
using Polygon = std::vector<Point>;   // closed (the last vertex joins the first), either orientation

// A black-and-white picture of a region: pixel (c, r) is solid where material is, row 0 the
// top row as images store it; pixel c of row r covers [x0 + c h, x0 + (c + 1) h] ×
// [y0 + (rows − 1 − r) h, y0 + (rows − r) h] with h the pixel size.
struct Raster {
    int columns = 0, rows = 0;
    double pixel = 0.0;        // h, m
    double x0 = 0.0, y0 = 0.0;  // the lower left corner, m
    std::vector<std::uint8_t> solid;  // rows × columns, 1 where material is

    bool solid_at(int column, int row) const { return solid[std::size_t(row) * std::size_t(columns) + std::size_t(column)] != 0; }
};

// The outline with its holes, or a raster (then `outline` and `holes` are empty).
struct Region {
    Polygon outline;
    std::vector<Polygon> holes;
    std::optional<Raster> mask;
};

// The polygon of n vertices on the circle (counter-clockwise from angle 0): a circle's chord
// sags r (1 − cos(π/n)) inside it, 1.9e-5 r at the 512 the presets' circles take.
Polygon circle_polygon(double cx, double cy, double radius, int vertices = 512);

double signed_area(const Polygon& p);  // m², positive counter-clockwise
bool point_in_polygon(const Polygon& p, double x, double y);  // even–odd rule
double distance_to_polygon(const Polygon& p, double x, double y);  // to its nearest edge, m
double distance_to_polyline(const Polyline& p, double x, double y);
// Whether segments ab and cd share a point (touching counts).
bool segments_meet(Point a, Point b, Point c, Point d);

// What makes `p` no polygon of a region, or empty: fewer than 3 vertices, a vertex not finite,
// no area, or two edges that cross or touch (other than neighbours at their shared vertex).
std::string polygon_defect(const Polygon& p);
// What makes the region no region, or empty: its outline's or a hole's defect, a hole not
// wholly inside the outline, two holes that meet. The messages name "outline", "hole k" (from 0).
std::string region_defect(const Region& region);

Extent region_box(const Region& region);
double region_area(const Region& region);  // m²
bool region_contains(const Region& region, double x, double y);
// Whether the disk of radius r at (x, y) lies wholly inside the region: its centre inside and
// at least r from every edge (a raster: no void pixel, nor the raster's border, within r).
bool region_holds(const Region& region, double x, double y, double r);

// Moves `specimen` so that its box's lower left corner is the region's (both from their
// initial positions), then keeps the disks the region holds wholly, every one free, in their
// order; their rows are kept. Returns the kept disks' indices in the specimen as it was.
std::vector<std::int32_t> cut_to_region(Specimen& specimen, const Region& region);

// Drops the pairs whose line of centres meets one of the polylines (a notch or crack is not bonded across).
std::vector<std::pair<std::int32_t, std::int32_t>> pairs_not_crossing(const std::vector<std::pair<std::int32_t, std::int32_t>>& pairs,
                                                                      const DiskMotion& disks, const std::vector<Polyline>& cracks);

// The disks whose centre (initial position) lies inside the polygon, ascending.
std::vector<std::int32_t> disks_inside(const DiskModel& disks, const Polygon& polygon);

// The disks along a polygon and each one's piece of its perimeter: the disks whose surface is
// within `reach` of it with no other disk on the way (half their radius wide each side) from
// their centre to their nearest point of it — reach 2 R̄ takes the outer layer of a packing
// cut to the polygon, whatever gap a lattice's rows leave at an edge — sorted along the
// perimeter; a disk's piece runs between the midpoints to its neighbours. Each gets ∫ n ds
// over its piece, n the unit normal away from the material (outwards for an outline, into the
// hole for a hole): a stress σ loads the disk with σ · ∫ n ds per unit thickness, and the
// pieces' sum is ∮ n ds = 0, so a uniform stress loads the polygon in equilibrium.
struct PerimeterShares {
    std::vector<std::int32_t> disk;  // ascending along the perimeter
    std::vector<double> nx, ny;      // ∫ n ds over its piece, m
    // ∫ x n_x ds, ∫ x n_y ds, ∫ y n_x ds, ∫ y n_y ds over it (m²): the traction's moment about
    // the origin, so that the piece's load is the traction's in moment too (their sum over the
    // perimeter is the area times the identity, and a uniform stress's moment vanishes).
    std::vector<double> xnx, xny, ynx, yny;
};
PerimeterShares perimeter_shares(const DiskModel& disks, const Polygon& polygon, double reach, bool outline);

}  // namespace rockdem::sim
