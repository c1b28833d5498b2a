// The uniaxial test driver (sim/lab/uniaxial_test.h) on a square packing built by sim alone:
// in its elastic range the specimen's E is the contacts' E_n exactly (model.md §6), by either
// solver, in either sense, and the test stops once it reaches its protocol's strain.
#include "sim/lab/uniaxial_test.h"

#include "sim_params.h"

#include <doctest/doctest.h>

#include <cmath>

using namespace rockdem::sim;

namespace {

UniaxialResult run(bool implicit, bool tension, double max_strain) {
    rockdem::test::BondedPacking b = rockdem::test::bonded_square_packing(6, 12);
    UniaxialProtocol p;
    p.tension = tension;
    p.max_strain = max_strain;
    p.strain_rate = 1.0;
    const SolverChoice solver = implicit ? SolverChoice(ImplicitSettings{}) : SolverChoice(ExplicitSettings{});
    UniaxialTest test(b.assembly, rockdem::test::kimachi(), solver, p, b.frame);
    while (test.step()) {
    }
    return test.finish();
}

}  // namespace

TEST_SUITE_BEGIN("physics");

// Below the first elastic limit (σ_T/E_n = 7.1e-4 in a contact, which the square packing
// reaches at the same strain) the secant σ/ε of the last row is E_n: to 1e-9 implicit
// (quasi-static, no inertia), to 1 % explicit (the grips' inertia at a strain rate of 1/s).
TEST_CASE("uniaxial test: the square packing's E is E_n in traction and compression – by both solvers") {
    const double e_n = rockdem::test::kimachi().normal_modulus;
    for (const bool implicit : {false, true})
        for (const bool tension : {true, false}) {
            CAPTURE(implicit);
            CAPTURE(tension);
            const UniaxialResult r = run(implicit, tension, 3e-4);
            REQUIRE(r.rows.size() > 2);
            const MacroRow& last = r.rows.back();
            // Stopped at the first step that reaches max_strain (an implicit load step may pass it).
            CHECK(std::abs(last.strain) >= 3e-4 * (1.0 - 1e-12));
            CHECK(std::abs(r.rows[r.rows.size() - 2].strain) < 3e-4);
            CHECK((last.strain > 0) == tension);
            CHECK((last.stress > 0) == tension);
            CHECK(last.stress / last.strain == doctest::Approx(e_n).epsilon(implicit ? 1e-9 : 1e-2));
            CHECK(last.broken_tension + last.broken_shear == 0);
            CHECK(r.first_crack.step < 0);
        }
}

TEST_SUITE_END();
