// The random dense polydisperse packing (sim/packing/deposition.h): seeded and repeatable,
// every disk inside the box, none overlapping, each at rest on the floor or on two supports,
// and the grips, frame and rows as documented.
#include "sim/packing/deposition.h"

#include <doctest/doctest.h>

#include <stdexcept>

#include <algorithm>
#include <cmath>

using namespace rockdem::sim;

namespace {

DepositionSpec small_box(double spread, std::uint64_t seed) {
    DepositionSpec spec;
    spec.width = 10e-3;
    spec.height = 10e-3;
    spec.radius_spread = spread;
    spec.seed = seed;
    return spec;
}

}  // namespace

TEST_SUITE_BEGIN("unit");

// A packing is a function of its spec: the same seed gives the same bits, another seed another packing.
TEST_CASE("deposition is repeatable by seed") {
    const Specimen a = deposit_packing(small_box(0.3, 5)), b = deposit_packing(small_box(0.3, 5)), c = deposit_packing(small_box(0.3, 6));
    CHECK(a.disks.x == b.disks.x);
    CHECK(a.disks.y == b.disks.y);
    CHECK(a.disks.radius == b.disks.radius);
    CHECK(a.disks.x != c.disks.x);
}

// Geometry: radii in mean × (1 ± spread), inside the box, no overlaps, each disk on the floor or touching two of {disks, walls}.
TEST_CASE("every disk lies in the box, overlaps none and rests on two supports or the floor") {
    for (const double spread : {0.05, 0.3, 0.6}) {
        const DepositionSpec spec = small_box(spread, 3);
        const Specimen s = deposit_packing(spec);
        const Disks& d = s.disks;
        const double r = spec.mean_radius, touch = 1e-9 * r;
        REQUIRE(d.size() > 50);
        int unsupported = 0, overlapping = 0;
        for (std::size_t i = 0; i < d.size(); ++i) {
            CHECK(d.radius[i] >= r * (1.0 - spread) * (1.0 - 1e-12));
            CHECK(d.radius[i] <= r * (1.0 + spread) * (1.0 + 1e-12));
            CHECK(d.x[i] - d.radius[i] >= -touch);
            CHECK(d.x[i] + d.radius[i] <= spec.width + touch);
            CHECK(d.y[i] - d.radius[i] >= -touch);
            CHECK(d.y[i] + d.radius[i] <= spec.height);
            int supports = int(d.x[i] - d.radius[i] < touch) + int(spec.width - d.x[i] - d.radius[i] < touch);
            for (std::size_t j = 0; j < d.size(); ++j) {
                if (j == i) continue;
                const double gap = std::hypot(d.x[j] - d.x[i], d.y[j] - d.y[i]) - d.radius[i] - d.radius[j];
                overlapping += int(gap < -touch);
                supports += int(gap < touch);
            }
            if (d.y[i] - d.radius[i] >= touch && supports < 2) ++unsupported;
        }
        CHECK(overlapping == 0);
        CHECK(unsupported == 0);
        CHECK(porosity(s) > 0.15);  // random dense disks: about 0.2, with the walls' loosening
        CHECK(porosity(s) < 0.30);
    }
}

// Grips are the 1.5 R̄ bands at the floor and under the top surface; H is between their mean centre heights.
TEST_CASE("grips, frame and rows follow the documented bands") {
    const DepositionSpec spec = small_box(0.3, 11);
    const Specimen s = deposit_packing(spec);
    const Disks& d = s.disks;
    const double band = 1.5 * spec.mean_radius;
    double top = 0.0;
    for (std::size_t k = 0; k < d.size(); ++k) top = std::max(top, d.y[k] + d.radius[k]);
    double bottom_sum = 0.0, top_sum = 0.0;
    int bottoms = 0, tops = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
        const DiskRole expected = d.y[k] - d.radius[k] < band      ? DiskRole::bottom_grip
                                  : d.y[k] + d.radius[k] > top - band ? DiskRole::top_grip
                                                                      : DiskRole::free;
        CHECK(d.role[k] == expected);
        CHECK(s.row[k] == std::int32_t(d.y[k] / (2.0 * spec.mean_radius)));
        if (expected == DiskRole::bottom_grip) {
            bottom_sum += d.y[k];
            ++bottoms;
        } else if (expected == DiskRole::top_grip) {
            top_sum += d.y[k];
            ++tops;
        }
    }
    REQUIRE(bottoms > 0);
    REQUIRE(tops > 0);
    CHECK(s.width == spec.width);
    CHECK(s.box_height == top);
    CHECK(s.height == doctest::Approx(top_sum / tops - bottom_sum / bottoms));
    CHECK(top > spec.height - 2.0 * spec.mean_radius);  // filled to the top
}

// Equal radii meet in exact triple contacts that the rolling misses: the drops then overlap and
// the box never fills. Refused once more disks than the box holds are placed, not run for ever.
TEST_CASE("deposition: equal radii are refused, not deposited for ever") {
    DepositionSpec spec;
    spec.width = 10e-3;
    spec.height = 10e-3;
    spec.radius_spread = 0.0;
    CHECK_THROWS_AS(deposit_packing(spec), std::invalid_argument);
    spec.radius_spread = 1e-9;  // the least spread settles
    CHECK(deposit_packing(spec).disks.size() > 50);
}

TEST_SUITE_END();
