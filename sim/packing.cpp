#include "packing.h"

#include "random.h"

#include <box2d/b2_dynamic_tree.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rockdem::sim {

Specimen lattice_specimen(const LatticeSpec& spec) {
    Specimen s;
    const double r = spec.radius;
    const bool hexagonal = spec.lattice == Lattice::hexagonal;
    const double row_pitch = hexagonal ? std::sqrt(3.0) * r : 2.0 * r;
    for (int row = 0; row < spec.rows; ++row) {
        const double shift = hexagonal && row % 2 == 1 ? r : 0.0;
        const DiskRole role = row == 0 ? DiskRole::bottom_grip : row == spec.rows - 1 ? DiskRole::top_grip : DiskRole::free;
        for (int column = 0; column < spec.columns; ++column) {
            s.disks.add(r + 2.0 * r * column + shift, r + row_pitch * row, r, role);
            s.row.push_back(row);
        }
    }
    s.width = 2.0 * r * spec.columns;
    s.height = row_pitch * (spec.rows - 1);
    s.box_height = s.height + 2.0 * r;
    return s;
}

void perturb(Specimen& s, const Perturbation& p) {
    Random random(p.seed);
    Disks& d = s.disks;
    for (std::size_t k = 0; k < d.size(); ++k) {
        // Draw the same numbers for every disk, so one disk's fate does not shift the others'.
        const double chosen = random.uniform();
        const double dx = random.uniform(-1.0, 1.0), dy = random.uniform(-1.0, 1.0);
        const double scale = random.uniform(1.0 - p.radius_scatter, 1.0 + p.radius_scatter);
        if (d.role[k] != DiskRole::free || chosen >= p.fraction) continue;
        const double r = d.radius[k];
        d.x[k] += p.amplitude * r * dx;
        d.y[k] += p.amplitude * r * dy;
        d.radius[k] = r * scale;
        d.x0[k] = d.x[k];
        d.y0[k] = d.y[k];
    }
}

void cut_disc(Specimen& s, double diameter) {
    const Disks& d = s.disks;
    const Extent box = initial_extent(d);
    const double cx = 0.5 * (box.left + box.right), cy = 0.5 * (box.bottom + box.top);
    Disks disc;
    std::vector<std::int32_t> rows;
    for (std::size_t k = 0; k < d.size(); ++k) {
        if (std::hypot(d.x0[k] - cx, d.y0[k] - cy) + d.radius[k] > 0.5 * diameter) continue;
        disc.add(d.x0[k], d.y0[k], d.radius[k], DiskRole::free);
        if (k < s.row.size()) rows.push_back(s.row[k]);
    }
    s.disks = std::move(disc);
    s.row = std::move(rows);
}

double porosity(const Specimen& s) {
    double solid = 0.0;
    for (double r : s.disks.radius) solid += std::numbers::pi * r * r;
    return 1.0 - solid / (s.width * s.box_height);
}

namespace {

struct PairCollector {
    const Disks& disks;
    const b2DynamicTree& tree;
    double scale;
    double tolerance;
    std::int32_t query;
    std::vector<std::pair<std::int32_t, std::int32_t>>& out;

    bool QueryCallback(std::int32_t proxy) {
        const auto other = std::int32_t(reinterpret_cast<std::intptr_t>(tree.GetUserData(proxy)));
        if (other <= query) return true;
        const double ra = disks.radius[query], rb = disks.radius[other];
        const double gap = std::hypot(disks.x[other] - disks.x[query], disks.y[other] - disks.y[query]) - ra - rb;
        if (gap < tolerance * 2.0 * ra * rb / (ra + rb)) out.emplace_back(query, other);
        return true;
    }
};

}  // namespace

std::vector<std::pair<std::int32_t, std::int32_t>> find_bond_pairs(const Disks& disks, double tolerance) {
    std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
    if (disks.size() == 0) return pairs;
    double mean_radius = 0.0;
    for (double r : disks.radius) mean_radius += r;
    mean_radius /= double(disks.size());
    // Box2D works in float with a 0.1-unit margin: one unit is the mean radius here.
    const double scale = 1.0 / mean_radius;
    const auto box = [&](std::size_t k, double extra) {
        const double reach = (disks.radius[k] + extra) * scale;
        b2AABB aabb;
        aabb.lowerBound.Set(float(disks.x[k] * scale - reach), float(disks.y[k] * scale - reach));
        aabb.upperBound.Set(float(disks.x[k] * scale + reach), float(disks.y[k] * scale + reach));
        return aabb;
    };
    b2DynamicTree tree;
    for (std::size_t k = 0; k < disks.size(); ++k)
        tree.CreateProxy(box(k, 0.0), reinterpret_cast<void*>(static_cast<std::intptr_t>(k)));
    for (std::size_t k = 0; k < disks.size(); ++k) {
        PairCollector collector{disks, tree, scale, tolerance, std::int32_t(k), pairs};
        tree.Query(&collector, box(k, 2.0 * tolerance * disks.radius[k]));  // R̄ ≤ 2 R_k
    }
    std::sort(pairs.begin(), pairs.end());
    return pairs;
}

}  // namespace rockdem::sim
