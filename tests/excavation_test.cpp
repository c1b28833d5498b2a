// A boundary-value problem (sim/lab/excavation.h): the outline's tractions install the in-situ
// stress in a hexagonal lattice (its mean within 2 %), with either solver; an excavation takes
// the disks away and relaxes their support, and the two solvers agree on the stress it leaves
// at the wall; Kirsch's formulas are exact at the wall and far away.
#include "sim/lab/excavation.h"
#include "sim/lab/opening_stress.h"
#include "sim_params.h"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

using namespace rockdem::sim;

namespace {

constexpr double radius = 0.5e-3;

struct Block {
    Assembly assembly;
    Region region;
    PerimeterShares outline;
};

// A hexagonal lattice cut to a square of side 2 half_width about the origin, bonded.
Block square_block(double half_width) {
    Block b;
    b.region.outline = {{-half_width, -half_width}, {half_width, -half_width}, {half_width, half_width}, {-half_width, half_width}};
    const int columns = int(std::ceil(2.0 * half_width / (2.0 * radius))) + 1, rows = int(std::ceil(2.0 * half_width / (std::sqrt(3.0) * radius))) + 1;
    Specimen s = lattice_specimen({Lattice::hexagonal, columns, rows, radius});
    cut_to_region(s, b.region);
    const auto bonds = find_bond_pairs(s.disks, 0.1);
    b.assembly.set_disks(std::move(s.disks), 2170.0, 1.0);
    for (const auto& [i, j] : bonds) b.assembly.add_bond(i, j);
    b.outline = perimeter_shares(b.assembly.model.disks, b.region.outline, 2.0 * radius, true);
    return b;
}

SolverChoice solver(bool implicit) {
    if (!implicit) return SolverChoice(ExplicitSettings{});
    return SolverChoice(ImplicitSettings{});
}

const StressTensor in_situ{-0.5e6, -1e6, 0.1e6};  // elastic: every contact of the block stays so

}  // namespace

TEST_SUITE_BEGIN("physics");

TEST_CASE("Kirsch's solution: 3σ1 − σ3 at the wall across σ1, 3σ3 − σ1 along it, the far field far away, no traction on the wall") {
    const StressTensor far{-1e6, -3e6, 0.0};  // σ1 = 3 MPa of compression along y
    const double a = 1.0;
    CHECK(kirsch_stress(far, a, a, 0.0).tt == doctest::Approx(3.0 * -3e6 - -1e6));
    CHECK(kirsch_stress(far, a, a, 0.5 * std::numbers::pi).tt == doctest::Approx(3.0 * -1e6 - -3e6));
    for (double angle : {0.0, 0.3, 1.1, 2.0}) {
        CHECK(std::abs(kirsch_stress(far, a, a, angle).rr) < 1e-6);
        CHECK(std::abs(kirsch_stress(far, a, a, angle).rt) < 1e-6);
        const PolarStress at_far = kirsch_stress(far, a, 1e4, angle), exact = polar_components(far, angle);
        CHECK(at_far.rr == doctest::Approx(exact.rr).epsilon(1e-6));
        CHECK(at_far.tt == doctest::Approx(exact.tt).epsilon(1e-6));
    }
    const PrincipalStress p = principal_stresses({-1e6, -3e6, 0.0});
    CHECK(p.major == doctest::Approx(-3e6));
    CHECK(p.minor == doctest::Approx(-1e6));
    CHECK(std::abs(std::abs(p.major_angle) - 0.5 * std::numbers::pi) < 1e-12);
    CHECK(principal_stresses({-3e6, -1e6, 0.0}).major_angle == doctest::Approx(0.0));
}

TEST_CASE("the outline's tractions install the in-situ stress within 2 % (mean), with either solver") {
    for (bool implicit : {false, true}) {
        CAPTURE(implicit);
        Block b = square_block(60 * radius);
        ExcavationProtocol p;
        p.in_situ = in_situ;
        const ExcavationResult r = run_excavation(b.assembly, ContactChoice(rockdem::test::kimachi()), solver(implicit), p, b.outline);
        REQUIRE(r.stopped_because == "done");
        for (const ExcavationStage& s : r.stages) CHECK(s.settled);
        CHECK(r.stages.back().yielded == 0);
        const StressSamples samples = sample_stress(b.assembly.model, b.assembly.state, b.region, 6 * radius, 6 * radius, 2 * radius);
        CAPTURE(samples.mean.xx);
        CAPTURE(samples.mean.yy);
        CAPTURE(samples.mean.xy);
        CAPTURE(samples.spread.yy);
        CHECK(samples.samples > 20);
        const double scale = std::hypot(in_situ.xx, in_situ.yy);
        CHECK(std::abs(samples.mean.xx - in_situ.xx) < 0.02 * std::abs(in_situ.xx));
        CHECK(std::abs(samples.mean.yy - in_situ.yy) < 0.02 * std::abs(in_situ.yy));
        CHECK(std::abs(samples.mean.xy - in_situ.xy) < 0.02 * scale);
    }
}

TEST_CASE("an excavation removes the disks inside and relaxes their support; both solvers leave the same stress at the wall") {
    const double a = 12 * radius;
    PolarStress wall[2];
    for (bool implicit : {false, true}) {
        CAPTURE(implicit);
        Block b = square_block(60 * radius);
        const std::size_t before = b.assembly.size();
        ExcavationProtocol p;
        p.in_situ = in_situ;
        p.excavation = circle_polygon(0.0, 0.0, a);
        p.stages = 3;
        const ExcavationResult r = run_excavation(b.assembly, ContactChoice(rockdem::test::kimachi()), solver(implicit), p, b.outline);
        REQUIRE(r.stopped_because == "done");
        CHECK(r.removed > 0);
        CHECK(b.assembly.size() == before - r.removed);
        CHECK(r.kept.size() == b.assembly.size());
        CHECK(!r.wall.empty());
        for (std::size_t k = 0; k < b.assembly.size(); ++k)
            CHECK(std::hypot(b.assembly.model.disks.x0[k], b.assembly.model.disks.y0[k]) >= a);
        REQUIRE(r.stages.size() == 4 + 3);
        CHECK(r.stages.back().excavation);
        CHECK(r.stages.back().load == 0.0);
        CHECK(r.stages.back().settled);
        // Across σ1 (here near x), where the hoop stress is largest.
        const PrincipalStress principal = principal_stresses(in_situ);
        const double across = principal.major_angle + 0.5 * std::numbers::pi;
        wall[implicit] = polar_components(
            sector_stress(b.assembly.model, b.assembly.state, 0.0, 0.0, a, a + 6 * radius, across, std::numbers::pi / 12), across);
    }
    CAPTURE(wall[0].tt);
    CAPTURE(wall[1].tt);
    CAPTURE(wall[0].rr);
    CAPTURE(wall[1].rr);
    // Concentrated as Kirsch's field is over the same band, to 15 % on this small opening (a = 12 R).
    const double across = principal_stresses(in_situ).major_angle + 0.5 * std::numbers::pi;
    const PolarStress kirsch = polar_components(kirsch_sector_average(in_situ, a, a, a + 6 * radius, across, std::numbers::pi / 12), across);
    CAPTURE(kirsch.tt);
    CHECK(wall[0].tt == doctest::Approx(kirsch.tt).epsilon(0.15));
    CHECK(wall[1].tt == doctest::Approx(wall[0].tt).epsilon(0.02));
    CHECK(std::abs(wall[1].rr - wall[0].rr) < 0.02 * std::abs(wall[0].tt));
}
