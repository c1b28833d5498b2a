#include "sim/packing/region.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rockdem::sim {

namespace {

double cross(Point o, Point a, Point b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

double distance_to_segment(Point a, Point b, double x, double y, double* along = nullptr) {
    const double dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
    const double t = length2 > 0.0 ? std::clamp(((x - a.x) * dx + (y - a.y) * dy) / length2, 0.0, 1.0) : 0.0;
    if (along) *along = t;
    return std::hypot(x - (a.x + t * dx), y - (a.y + t * dy));
}

// Whether the point q on the line of a and b lies within the segment ab's box.
bool within_box(Point a, Point b, Point q) {
    return std::min(a.x, b.x) <= q.x && q.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= q.y && q.y <= std::max(a.y, b.y);
}

Point vertex(const Polygon& p, std::size_t k) { return p[k % p.size()]; }

bool polygons_meet(const Polygon& a, const Polygon& b) {
    for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j)
            if (segments_meet(vertex(a, i), vertex(a, i + 1), vertex(b, j), vertex(b, j + 1))) return true;
    return false;
}

// The raster's pixel square nearest-distance test: whether any void pixel (or the raster's
// border) lies within r of (x, y).
bool raster_holds(const Raster& m, double x, double y, double r) {
    const double h = m.pixel;
    const double left = x - r, right = x + r, bottom = y - r, top = y + r;
    if (left < m.x0 || bottom < m.y0 || right > m.x0 + h * m.columns || top > m.y0 + h * m.rows) return false;
    const int c0 = std::max(0, int(std::floor((left - m.x0) / h))), c1 = std::min(m.columns - 1, int(std::floor((right - m.x0) / h)));
    const int b0 = std::max(0, int(std::floor((bottom - m.y0) / h))), b1 = std::min(m.rows - 1, int(std::floor((top - m.y0) / h)));
    for (int b = b0; b <= b1; ++b)      // b: pixel rows counted from the bottom
        for (int c = c0; c <= c1; ++c) {
            if (m.solid_at(c, m.rows - 1 - b)) continue;
            const double px = std::clamp(x, m.x0 + c * h, m.x0 + (c + 1) * h), py = std::clamp(y, m.y0 + b * h, m.y0 + (b + 1) * h);
            if (std::hypot(px - x, py - y) < r) return false;
        }
    return true;
}

}  // namespace

Polygon circle_polygon(double cx, double cy, double radius, int vertices) {
    Polygon p;
    for (int k = 0; k < vertices; ++k) {
        const double angle = 2.0 * std::numbers::pi * k / vertices;
        p.push_back({cx + radius * std::cos(angle), cy + radius * std::sin(angle)});
    }
    return p;
}

double signed_area(const Polygon& p) {
    double twice = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) twice += p[k].x * vertex(p, k + 1).y - vertex(p, k + 1).x * p[k].y;
    return 0.5 * twice;
}

bool point_in_polygon(const Polygon& p, double x, double y) {
    bool inside = false;
    for (std::size_t k = 0, prev = p.size() - 1; k < p.size(); prev = k++) {
        const Point a = p[prev], b = p[k];
        if ((a.y > y) != (b.y > y) && x < a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
    }
    return inside;
}

double distance_to_polygon(const Polygon& p, double x, double y) {
    double nearest = INFINITY;
    for (std::size_t k = 0; k < p.size(); ++k) nearest = std::min(nearest, distance_to_segment(p[k], vertex(p, k + 1), x, y));
    return nearest;
}

double distance_to_polyline(const Polyline& p, double x, double y) {
    double nearest = INFINITY;
    for (std::size_t k = 0; k + 1 < p.size(); ++k) nearest = std::min(nearest, distance_to_segment(p[k], p[k + 1], x, y));
    return nearest;
}

bool segments_meet(Point a, Point b, Point c, Point d) {
    const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
    return (d1 == 0 && within_box(c, d, a)) || (d2 == 0 && within_box(c, d, b)) || (d3 == 0 && within_box(a, b, c)) ||
           (d4 == 0 && within_box(a, b, d));
}

std::string polygon_defect(const Polygon& p) {
    if (p.size() < 3) return "expected a polygon of 3 vertices at least, found " + std::to_string(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        if (!std::isfinite(p[k].x) || !std::isfinite(p[k].y)) return "vertex " + std::to_string(k) + " is not finite";
    if (!(std::abs(signed_area(p)) > 0.0)) return "the polygon encloses no area";
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            const bool neighbours = j == i + 1 || (i == 0 && j == n - 1);
            if (neighbours) {
                // Neighbours share a vertex; they must not fold back over each other.
                const Point shared = j == i + 1 ? p[j] : p[0];
                const Point u = j == i + 1 ? p[i] : vertex(p, 1), w = j == i + 1 ? vertex(p, j + 1) : p[n - 1];
                if (cross(shared, u, w) == 0.0 && (u.x - shared.x) * (w.x - shared.x) + (u.y - shared.y) * (w.y - shared.y) > 0.0)
                    return "edges " + std::to_string(i) + " and " + std::to_string(j) + " fold back over each other";
                continue;
            }
            if (segments_meet(p[i], vertex(p, i + 1), p[j], vertex(p, j + 1)))
                return "edges " + std::to_string(i) + " and " + std::to_string(j) + " cross (a polygon must not intersect itself)";
        }
    return {};
}

std::string region_defect(const Region& region) {
    if (region.mask) return {};
    if (std::string d = polygon_defect(region.outline); !d.empty()) return "outline: " + d;
    for (std::size_t k = 0; k < region.holes.size(); ++k) {
        const Polygon& hole = region.holes[k];
        const std::string name = "hole " + std::to_string(k);
        if (std::string d = polygon_defect(hole); !d.empty()) return name + ": " + d;
        if (polygons_meet(hole, region.outline) || !point_in_polygon(region.outline, hole[0].x, hole[0].y))
            return name + " does not lie wholly inside the outline";
        for (std::size_t j = 0; j < k; ++j)
            if (polygons_meet(hole, region.holes[j]) || point_in_polygon(region.holes[j], hole[0].x, hole[0].y) ||
                point_in_polygon(hole, region.holes[j][0].x, region.holes[j][0].y))
                return name + " and hole " + std::to_string(j) + " overlap";
    }
    return {};
}

Extent region_box(const Region& region) {
    if (region.mask) {
        const Raster& m = *region.mask;
        return {m.x0, m.x0 + m.pixel * m.columns, m.y0, m.y0 + m.pixel * m.rows};
    }
    Extent e{INFINITY, -INFINITY, INFINITY, -INFINITY};
    for (const Point& q : region.outline) {
        e.left = std::min(e.left, q.x);
        e.right = std::max(e.right, q.x);
        e.bottom = std::min(e.bottom, q.y);
        e.top = std::max(e.top, q.y);
    }
    return e;
}

double region_area(const Region& region) {
    if (region.mask) {
        const Raster& m = *region.mask;
        return double(std::count(m.solid.begin(), m.solid.end(), std::uint8_t(1))) * m.pixel * m.pixel;
    }
    double area = std::abs(signed_area(region.outline));
    for (const Polygon& hole : region.holes) area -= std::abs(signed_area(hole));
    return area;
}

bool region_contains(const Region& region, double x, double y) {
    if (region.mask) {
        const Raster& m = *region.mask;
        const int c = int(std::floor((x - m.x0) / m.pixel)), b = int(std::floor((y - m.y0) / m.pixel));
        return c >= 0 && b >= 0 && c < m.columns && b < m.rows && m.solid_at(c, m.rows - 1 - b);
    }
    if (!point_in_polygon(region.outline, x, y)) return false;
    return std::none_of(region.holes.begin(), region.holes.end(), [&](const Polygon& hole) { return point_in_polygon(hole, x, y); });
}

bool region_holds(const Region& region, double x, double y, double r) {
    // A disk touching an edge is held: a lattice moved to a region's corner touches its edges
    // to within rounding.
    const double reach = r * (1.0 - 1e-9);
    if (region.mask) return raster_holds(*region.mask, x, y, reach);
    if (!region_contains(region, x, y) || distance_to_polygon(region.outline, x, y) < reach) return false;
    return std::none_of(region.holes.begin(), region.holes.end(), [&](const Polygon& hole) { return distance_to_polygon(hole, x, y) < reach; });
}

std::vector<std::int32_t> cut_to_region(Specimen& s, const Region& region) {
    const Disks& d = s.disks;
    const Extent packing = initial_extent(d), target = region_box(region);
    const double dx = target.left - packing.left, dy = target.bottom - packing.bottom;
    Disks cut;
    std::vector<std::int32_t> rows, kept;
    for (std::size_t k = 0; k < d.size(); ++k) {
        const double x = d.x0[k] + dx, y = d.y0[k] + dy;
        if (!region_holds(region, x, y, d.radius[k])) continue;
        cut.add(x, y, d.radius[k], DiskRole::free);
        if (k < s.row.size()) rows.push_back(s.row[k]);
        kept.push_back(std::int32_t(k));
    }
    s.disks = std::move(cut);
    s.row = std::move(rows);
    return kept;
}

std::vector<std::pair<std::int32_t, std::int32_t>> pairs_not_crossing(const std::vector<std::pair<std::int32_t, std::int32_t>>& pairs,
                                                                      const DiskMotion& disks, const std::vector<Polyline>& cracks) {
    std::vector<std::pair<std::int32_t, std::int32_t>> kept;
    kept.reserve(pairs.size());
    for (const auto& [i, j] : pairs) {
        const Point a{disks.x[std::size_t(i)], disks.y[std::size_t(i)]}, b{disks.x[std::size_t(j)], disks.y[std::size_t(j)]};
        const bool crossed = std::any_of(cracks.begin(), cracks.end(), [&](const Polyline& crack) {
            for (std::size_t k = 0; k + 1 < crack.size(); ++k)
                if (segments_meet(a, b, crack[k], crack[k + 1])) return true;
            return false;
        });
        if (!crossed) kept.emplace_back(i, j);
    }
    return kept;
}

std::vector<std::int32_t> disks_inside(const DiskModel& disks, const Polygon& polygon) {
    std::vector<std::int32_t> inside;
    for (std::size_t k = 0; k < disks.size(); ++k)
        if (point_in_polygon(polygon, disks.x0[k], disks.y0[k])) inside.push_back(std::int32_t(k));
    return inside;
}

PerimeterShares perimeter_shares(const DiskModel& disks, const Polygon& polygon, double reach, bool outline) {
    const std::size_t n = polygon.size();
    std::vector<double> start(n + 1, 0.0);  // arc length at each vertex
    for (std::size_t k = 0; k < n; ++k)
        start[k + 1] = start[k] + std::hypot(vertex(polygon, k + 1).x - polygon[k].x, vertex(polygon, k + 1).y - polygon[k].y);
    const double perimeter = start[n];
    // Away from the material: outwards of a counter-clockwise outline is to the right of its edges.
    const double turn = (signed_area(polygon) > 0.0) == outline ? 1.0 : -1.0;
    struct Candidate {
        double at;      // arc length of its nearest point of the perimeter
        std::int32_t disk;
        Point nearest;
        bool operator<(const Candidate& o) const { return at < o.at || (at == o.at && disk < o.disk); }
    };
    std::vector<Candidate> near;
    double largest = 0.0;
    for (std::size_t k = 0; k < disks.size(); ++k) {
        double best = INFINITY, at = 0.0;
        Point nearest;
        for (std::size_t e = 0; e < n; ++e) {
            double t = 0.0;
            const Point a = polygon[e], b = vertex(polygon, e + 1);
            const double d = distance_to_segment(a, b, disks.x0[k], disks.y0[k], &t);
            if (d < best) {
                best = d;
                at = start[e] + t * (start[e + 1] - start[e]);
                nearest = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
            }
        }
        if (best - disks.radius[k] > reach) continue;
        near.push_back({at, std::int32_t(k), nearest});
        largest = std::max(largest, disks.radius[k]);
    }
    std::sort(near.begin(), near.end());
    // A disk is on the outline where the way from its centre to its nearest point of the
    // perimeter, half its radius wide each side, passes through no other disk near it (a
    // lattice's second row, in the hollows of the first, is not; the rows of a hexagonal
    // lattice that meet a side alternately both are).
    const double window = reach + 4.0 * largest;
    std::vector<std::pair<double, std::int32_t>> placed;
    for (std::size_t k = 0; k < near.size(); ++k) {
        const Candidate& c = near[k];
        const Point centre{disks.x0[std::size_t(c.disk)], disks.y0[std::size_t(c.disk)]};
        bool hidden = false;
        for (std::size_t step = 1; step < near.size() && !hidden; ++step) {
            const Candidate& o = near[(k + step) % near.size()];
            const Candidate& p = near[(k + near.size() - step % near.size()) % near.size()];
            const double ahead = std::remainder(o.at - c.at, perimeter), behind = std::remainder(c.at - p.at, perimeter);
            if (std::abs(ahead) > window && std::abs(behind) > window) break;
            for (const Candidate* other : {&o, &p}) {
                if (other->disk == c.disk) continue;
                const std::size_t d = std::size_t(other->disk);
                if (distance_to_segment(centre, c.nearest, disks.x0[d], disks.y0[d]) < disks.radius[d] + 0.5 * disks.radius[std::size_t(c.disk)])
                    hidden = true;
            }
        }
        if (!hidden) placed.emplace_back(c.at, c.disk);
    }
    PerimeterShares shares;
    // Adds ∫ n ds and ∫ x ⊗ n ds over arc lengths [from, to] ⊂ [0, perimeter] to piece k.
    const auto integrate = [&](std::size_t k, double from, double to) {
        for (std::size_t e = 0; e < n; ++e) {
            const double s0 = std::max(from, start[e]), s1 = std::min(to, start[e + 1]), length = start[e + 1] - start[e];
            if (s1 <= s0 || length <= 0.0) continue;
            const Point a = polygon[e], b = vertex(polygon, e + 1);
            const double ux = (b.x - a.x) / length, uy = (b.y - a.y) / length, part = s1 - s0;
            const double nx = turn * uy * part, ny = -turn * ux * part;  // n ds over the part
            const double mid = 0.5 * (s0 + s1) - start[e], cx = a.x + ux * mid, cy = a.y + uy * mid;  // its midpoint
            shares.nx[k] += nx;
            shares.ny[k] += ny;
            shares.xnx[k] += cx * nx;
            shares.xny[k] += cx * ny;
            shares.ynx[k] += cy * nx;
            shares.yny[k] += cy * ny;
        }
    };
    const std::size_t m = placed.size();
    for (auto* v : {&shares.nx, &shares.ny, &shares.xnx, &shares.xny, &shares.ynx, &shares.yny}) v->assign(m, 0.0);
    for (std::size_t k = 0; k < m; ++k) {
        shares.disk.push_back(placed[k].second);
        const double prev = k > 0 ? placed[k - 1].first : placed[m - 1].first - perimeter;
        const double next = k + 1 < m ? placed[k + 1].first : placed[0].first + perimeter;
        const double from = 0.5 * (prev + placed[k].first), to = 0.5 * (placed[k].first + next);
        // A piece that wraps round the perimeter's start is integrated in its two parts.
        if (from < 0.0) integrate(k, from + perimeter, perimeter);
        if (to > perimeter) integrate(k, 0.0, to - perimeter);
        integrate(k, std::max(from, 0.0), std::min(to, perimeter));
    }
    return shares;
}

}  // namespace rockdem::sim
