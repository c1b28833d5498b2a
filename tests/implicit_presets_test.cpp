// The implicit solver on the paper's presets: against exact results (model.md §6), the
// micromodel, the explicit solver, and its multigrid against its LU (the sim-only cases are
// implicit_solver_test.cpp).
#include "workbench/run/assembly_run.h"
#include "workbench/run/assembly_summary.h"
#include "workbench/run/post_peak.h"

#include "paper_sets.h"
#include "sim/solvers/implicit/implicit_solver.h"
#include "sim/lab/micromodel.h"
#include "sim/lab/uniaxial_test.h"
#include "workbench/output/assembly_outputs.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace rockdem;
using rockdem::test::preset;
using rockdem::test::with;
using rockdem::test::only;

namespace {

const std::vector<std::string> elastic = with(test::elastic_contacts, {"solver.kind=implicit"});

// Two disks, the bottom one gripped and the top one driven, their contact normalized by the
// control length L0 = 2R: the micromodel as an assembly.
sim::Assembly two_disk_assembly(double radius) {
    sim::Disks disks;
    disks.add(0.0, 0.0, radius, sim::DiskRole::bottom_grip);
    disks.add(0.0, 2.0 * radius, radius, sim::DiskRole::top_grip);
    sim::Assembly a;
    a.set_disks(std::move(disks), 2500.0, 1.0);
    a.add_bond(0, 1);
    a.state.contacts.length[0] = 2.0 * radius;
    return a;
}

}  // namespace

TEST_SUITE_BEGIN("physics");

TEST_CASE("implicit on the square packing: E = E_n and nu = 0 to 0.1 % and the peak lands on sigma_T/2" * doctest::test_suite("physics_slow")) {
    const workbench::Scenario s = preset("kimachi-sandstone-regular-traction", {"solver.kind=implicit", "test.max_strain=8e-4"});
    const auto run = only(workbench::run_assembly(s));
    CHECK(std::abs(*run.metrics.young_modulus / s.material.contact.normal_modulus - 1.0) < 1e-3);
    CHECK(std::abs(*run.poisson_ratio) < 1e-3);
    // Steps are cut to land on the first elastic limit: the peak is exact, not a step short.
    CHECK(std::abs(run.metrics.peak_stress / (s.material.contact.tension_strength / 2) - 1.0) < 1e-6);
    CHECK(run.result.rows.size() > 20);
}

// Steps land on the elastic limits from which a law softens (the snaps whose order makes the
// path) and cross those from which it hardens: with tension hardening after its strength, the
// square lattice's vertical contacts all yield inside one step, and the curve is still the
// micromodel's on both sides of the kink (the return mapping is exact for the monotonic step).
TEST_CASE("implicit: a load step crosses a limit from which the law hardens, and the lattice still follows its micromodel") {
    const workbench::Scenario s = preset("kimachi-sandstone-regular-traction",
                                         {"specimen.columns=6", "specimen.rows=12", "output.frames=0", "solver.kind=implicit", "test.max_strain=2e-3",
                                          "material.tension.b1=0", "material.tension.b2=2e9", "material.tension.b3=0", "material.tension.b4=1",
                                          "material.tension.b5=0"});
    const auto run = only(workbench::run_assembly(s));
    const sim::ContactParams& p = s.material.contact;
    // The lattice's vertical contacts carry twice the specimen's stress.
    const double yield_stress = p.tension_strength / 2;
    const auto first_yielded = std::find_if(run.result.rows.begin(), run.result.rows.end(), [](const sim::MacroRow& r) { return r.yielded > 0; });
    REQUIRE(first_yielded != run.result.rows.end());
    REQUIRE(first_yielded != run.result.rows.begin());
    MESSAGE("the yield is crossed from " << std::prev(first_yielded)->stress / yield_stress << " to " << first_yielded->stress / yield_stress
                                         << " of the yield stress, " << run.result.rows.size() << " rows");
    CHECK(std::prev(first_yielded)->stress < yield_stress * (1.0 - 1e-3));
    CHECK(first_yielded->stress > yield_stress * (1.0 + 1e-3));
    const double difference = workbench::max_difference_to_micromodel(run.result.rows, workbench::micromodel_of_square_packing(s), 1.0);
    MESSAGE("largest difference to the micromodel: " << difference << " of its peak");
    CHECK(difference < 1e-6);
}

TEST_CASE("implicit – hexagonal packing: E and nu of the finite specimen's linear solve to 0.5 %") {
    const workbench::Scenario s = preset("kimachi-sandstone-hexagonal-traction", elastic);
    const double en = s.material.contact.normal_modulus, et = s.material.contact.tangential_modulus;
    const double e_lattice = 2.0 * std::sqrt(3.0) * en * (en + et) / (3.0 * en + et);
    const auto run = only(workbench::run_assembly(s));
    MESSAGE("implicit hexagonal 25 x 50: E/E_lattice " << *run.metrics.young_modulus / e_lattice << ", nu " << *run.poisson_ratio);
    // model.md §6: the linear solve of this specimen gives 0.979 × the formula and ν = 0.192
    // (ν here from the side disks' mean displacement: 0.190).
    CHECK(std::abs(*run.metrics.young_modulus / e_lattice / 0.979 - 1.0) < 0.005);
    CHECK(std::abs(*run.poisson_ratio / 0.192 - 1.0) < 0.015);
}

TEST_CASE("implicit: the two-disk micromodel through the general solver – exactly") {
    for (const std::string name : {"kimachi-sandstone-micro-traction", "tako-sandstone-micro-traction", "akiyoshi-marble-micro-traction",
                             "akiyoshi-marble-micro-cyclic-traction", "akiyoshi-marble-micro-compression"}) {
        CAPTURE(name);
        const workbench::Scenario s = preset(name);
        const sim::ContactParams& p = s.material.contact;
        sim::MicroSpecimen specimen;
        specimen.radius_i = specimen.radius_j = s.specimen.radius;
        const std::vector<sim::MicroRow> micro = sim::run_micromodel(p, specimen, s.test.protocol);
        sim::Assembly a = two_disk_assembly(s.specimen.radius);
        const double l0 = 2.0 * s.specimen.radius;
        sim::ImplicitState run;
        sim::ImplicitSolver solver(a.model, a.state, run, p, sim::ImplicitSettings{}, l0, 1.0);
        double peak = 0.0, worst = 0.0;
        for (const sim::MicroRow& row : micro) peak = std::max(peak, std::abs(row.stress));
        for (const sim::MicroRow& row : micro) {
            REQUIRE(solver.solve_displacement(row.strain * l0).converged);
            const double stress = -a.state.disks.fy[1] / (l0 * a.model.thickness);
            worst = std::max(worst, std::abs(stress - row.stress));
        }
        CHECK(micro.size() > 100);
        CHECK(worst < 1e-9 * peak);
    }
}

TEST_CASE("implicit against explicit: E within 1 % and peak within 2 % and pre-peak curves within 1 % (10 x 20 specimens)" * doctest::test_suite("physics_slow")) {
    for (const std::string name : {"kimachi-sandstone-regular-traction", "akiyoshi-marble-regular-compression", "tako-sandstone-irregular-traction"}) {
        CAPTURE(name);
        const std::vector<std::string> small = {"specimen.columns=10", "specimen.rows=20", "output.frames=0"};
        // The explicit run at a slow rate: irregular packings slip-weaken with rate (0.396 MPa
        // at 1 /s, 0.373 at 1/16 /s on this specimen), the implicit solution is the static limit.
        const auto explicit_run = only(workbench::run_assembly(preset(name, with(small, {"test.strain_rate=0.0625"}))));
        const std::vector<std::string> peak_only = with(small, {"solver.kind=implicit", "test.max_strain=" + std::to_string(1.05 * explicit_run.metrics.strain_at_peak)});
        const auto implicit_run = only(workbench::run_assembly(preset(name, peak_only)));
        CHECK(std::abs(*implicit_run.metrics.young_modulus / *explicit_run.metrics.young_modulus - 1.0) < 0.01);
        CHECK(std::abs(implicit_run.metrics.peak_stress / explicit_run.metrics.peak_stress - 1.0) < 0.02);
        const workbench::CurveComparison d = workbench::compare_curves(explicit_run, implicit_run, workbench::loading_sign(preset(name)));
        MESSAGE(name << ": E " << *implicit_run.metrics.young_modulus / *explicit_run.metrics.young_modulus << ", peak "
                     << implicit_run.metrics.peak_stress / explicit_run.metrics.peak_stress << " of explicit; pre-peak difference "
                     << d.max_pre_peak_difference * 100 << " % of peak over " << d.compared_rows << " rows");
        CHECK(d.compared_rows > 10);
        CHECK(d.max_pre_peak_difference < 0.01);
    }
}

TEST_CASE("implicit predictor: in the irregular packing's elastic range most load steps need no correction, and none a second evaluation") {
    const auto run = only(workbench::run_assembly(preset("tako-sandstone-irregular-traction", {"specimen.configurations=1", "test.max_strain=2.5e-4",
                                                                                              "solver.kind=implicit", "output.frames=0"})));
    std::int64_t steps = 0, corrected = 0;
    for (const sim::MacroRow& r : run.result.rows) {
        if (r.control != sim::PathControl::displacement) continue;
        ++steps;
        corrected += r.iterations > 0;
    }
    MESSAGE("Tako 25 x 50 to 0.25 permille: " << corrected << " of " << steps << " steps corrected, " << run.result.evaluations << " evaluations");
    REQUIRE(steps > 50);
    // The last increment alone carried each corrected step's removal of the error before it
    // into the next prediction: 45 of 102 steps were corrected; the secant from the last
    // corrected state: 20; the quadratic through the last three, at most four of their spans
    // ahead: 8. Each step's state was evaluated once more on acceptance: 225 evaluations,
    // 1 + corrections per step without.
    CHECK(corrected * 10 < steps);
    CHECK(run.result.evaluations <= steps + 2 * corrected + 4);
}

TEST_CASE("implicit determinism: 1 and 2 threads give identical curve.csv") {
    const std::vector<std::string> one = {"specimen.configurations=1", "specimen.columns=10", "specimen.rows=20",
                                          "test.max_strain=3e-4", "solver.kind=implicit"};
    const auto a = workbench::assembly_curve_csv(workbench::run_assembly(preset("tako-sandstone-irregular-traction", one)));
    const auto b = workbench::assembly_curve_csv(
        workbench::run_assembly(preset("tako-sandstone-irregular-traction", with(one, {"solver.threads=2"}))));
    CHECK(a == b);
    CHECK(a.find(",displacement,") != std::string::npos);
}

TEST_CASE("implicit post-peak: where several contacts soften at once the explicit solver carries the step – and a row breaks") {
    const workbench::Scenario s = preset("kimachi-sandstone-regular-traction",
                                         {"specimen.columns=10", "specimen.rows=20", "solver.kind=implicit", "output.frames=0"});
    const auto run = only(workbench::run_assembly(s));
    CHECK(run.result.rows.back().broken_tension >= 10);  // one full row of vertical bonds
    CHECK(run.result.stopped_because == "post-peak stress below stop_fraction");
    // Jumps carry the branch points; once one has kept the softening row whole, Newton carries
    // the row's plateau to its break (without that, each of its displacement steps was followed
    // by a jump that broke nothing: 32 jumps before the break, now 4; the break strain within 1 %).
    int jumps_before_break = 0;
    for (const sim::MacroRow& r : run.result.rows) {
        if (r.broken_tension > 0) break;
        jumps_before_break += r.control == sim::PathControl::relaxation;
    }
    CHECK(jumps_before_break >= 1);
    CHECK(jumps_before_break <= 8);
    CHECK(std::abs(run.metrics.peak_stress / (s.material.contact.tension_strength / 2) - 1.0) < 1e-6);
}

// A jump the relaxation's step limit stops is counted and warned of (it was silent, issue 42).
TEST_CASE("implicit post-peak: relaxation jumps stopped by their step limit are counted – and warned of") {
    const std::vector<std::string> small = {"specimen.columns=10", "specimen.rows=20", "solver.kind=implicit", "output.frames=0"};
    const workbench::Scenario s = preset("kimachi-sandstone-regular-traction", small);
    const workbench::AssemblyRun settled = workbench::run_assembly(s);
    CHECK(settled.configurations.front().result.capped_relaxations == 0);
    // Its jumps settle in 150 to 200 steps.
    const workbench::Scenario cut = preset("kimachi-sandstone-regular-traction", with(small, {"solver.relaxation_max_steps=20"}));
    const workbench::AssemblyRun capped = workbench::run_assembly(cut);
    CHECK(capped.configurations.front().result.capped_relaxations > 0);
    const auto said = [](const workbench::RunSummary& r) {
        return std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) { return w.find("stopped at their step limit") != std::string::npos; });
    };
    CHECK(!said(workbench::summarize(s, settled)));
    CHECK(said(workbench::summarize(cut, capped)));
}

// Past the peak a relaxation jump settles to solver.post_peak_relaxation_tolerance, before it to
// solver.relaxation_tolerance: the peak is the same whatever the first, and the jumps past it
// take fewer explicit steps at the looser one.
TEST_CASE("implicit post-peak: the jumps past the peak settle to their own tolerance, and the peak does not depend on it") {
    const std::vector<std::string> small = {"specimen.columns=10", "specimen.rows=20", "solver.kind=implicit", "output.frames=0"};
    const auto strict = only(workbench::run_assembly(preset("kimachi-sandstone-regular-traction", with(small, {"solver.post_peak_relaxation_tolerance=1e-4"}))));
    const auto loose = only(workbench::run_assembly(preset("kimachi-sandstone-regular-traction", with(small, {"solver.post_peak_relaxation_tolerance=1e-2"}))));
    MESSAGE("jumps' explicit steps past the peak settled to 1e-4: " << strict.result.relaxation_steps << ", to 1e-2: " << loose.result.relaxation_steps);
    CHECK(loose.metrics.peak_stress == strict.metrics.peak_stress);
    CHECK(loose.result.relaxation_steps < strict.result.relaxation_steps);
    CHECK(loose.result.stopped_because == "post-peak stress below stop_fraction");
}

// The hexagonal Kimachi lattice's jumps raise the force 3.4 % each until one collapses the
// specimen. Redone from the running peak with half the travel, that jump found a higher
// equilibrium: the peak lies within the collapsing jump's travel, and the path up to that
// jump is the same row for row.
TEST_CASE("implicit: a jump from the peak that collapses the specimen is halved – and finds the peak within its travel" * doctest::test_suite("physics_slow")) {
    const std::vector<std::string> implicit = {"solver.kind=implicit", "output.frames=0"};
    const auto halved = only(workbench::run_assembly(preset("kimachi-sandstone-hexagonal-traction", implicit)));
    const auto whole = only(workbench::run_assembly(preset("kimachi-sandstone-hexagonal-traction", with(implicit, {"solver.min_jump_fraction=1"}))));
    const auto peak_row = [](const sim::UniaxialResult& r) {
        return std::size_t(std::max_element(r.rows.begin(), r.rows.end(), [](const sim::MacroRow& a, const sim::MacroRow& b) { return a.stress < b.stress; }) -
                           r.rows.begin());
    };
    const std::size_t whole_peak = peak_row(whole.result), halved_peak = peak_row(halved.result);
    MESSAGE("peak " << halved.metrics.peak_stress / 1e6 << " MPa at strain " << halved.result.rows[halved_peak].strain << " halved, "
                    << whole.metrics.peak_stress / 1e6 << " MPa at " << whole.result.rows[whole_peak].strain << " with whole jumps");
    REQUIRE(whole_peak + 1 < whole.result.rows.size());
    const sim::MacroRow& collapse = whole.result.rows[whole_peak + 1];
    REQUIRE(collapse.control == sim::PathControl::relaxation);
    CHECK(collapse.stress < 0.5 * whole.metrics.peak_stress);  // the mean of both grips, unsettled
    REQUIRE(halved_peak > whole_peak);
    for (std::size_t k = 0; k <= whole_peak; ++k) {
        CAPTURE(k);
        CHECK(halved.result.rows[k].strain == whole.result.rows[k].strain);
        CHECK(halved.result.rows[k].stress == whole.result.rows[k].stress);
    }
    CHECK(halved.metrics.peak_stress > whole.metrics.peak_stress);
    CHECK(halved.result.rows[halved_peak].strain < collapse.strain);
}

TEST_SUITE_END();

TEST_CASE("implicit multigrid: the Tako packing's elastic range by multigrid and GMRES follows the LU's curve to 1e-7 of the peak") {
    const std::vector<std::string> elastic_range = {"specimen.configurations=1", "test.max_strain=2.5e-4", "solver.kind=implicit", "output.frames=0"};
    const auto lu = only(workbench::run_assembly(preset("tako-sandstone-irregular-traction", elastic_range)));
    const auto multigrid = only(workbench::run_assembly(preset("tako-sandstone-irregular-traction", with(elastic_range, {"solver.multigrid_unknowns=1"}))));
    CHECK(lu.result.multigrid_builds == 0);
    CHECK(lu.result.factorizations >= 1);
    CHECK(multigrid.result.multigrid_builds >= 1);
    CHECK(multigrid.result.factorizations == 0);
    REQUIRE(multigrid.result.rows.size() == lu.result.rows.size());
    double largest = 0.0;
    for (std::size_t k = 0; k < lu.result.rows.size(); ++k) {
        CHECK(multigrid.result.rows[k].strain == doctest::Approx(lu.result.rows[k].strain).epsilon(1e-12));
        largest = std::max(largest, std::abs(multigrid.result.rows[k].stress - lu.result.rows[k].stress));
    }
    MESSAGE("largest stress difference " << largest / std::abs(lu.metrics.peak_stress) << " of the peak over " << lu.result.rows.size() << " rows; "
                                         << multigrid.result.multigrid_builds << " hierarchies, " << multigrid.result.newton_iterations << " Newton iterations (LU "
                                         << lu.result.newton_iterations << ")");
    CHECK(largest <= 1e-7 * std::abs(lu.metrics.peak_stress));
}

TEST_CASE("implicit multigrid: past the peak, where contacts soften, the solver turns to the LU and finds the LU's peak") {
    const std::vector<std::string> through_peak = {"specimen.configurations=1", "specimen.columns=10", "specimen.rows=20",
                                                   "solver.kind=implicit", "output.frames=0", "output.post_peak_branches=false"};
    const auto lu = only(workbench::run_assembly(preset("tako-sandstone-irregular-traction", through_peak)));
    const auto multigrid = only(workbench::run_assembly(preset("tako-sandstone-irregular-traction", with(through_peak, {"solver.multigrid_unknowns=1"}))));
    MESSAGE("peak " << multigrid.metrics.peak_stress / lu.metrics.peak_stress << " of the LU run's; " << multigrid.result.multigrid_builds
                    << " hierarchies and " << multigrid.result.factorizations << " LU factorizations (LU run: " << lu.result.factorizations << ")");
    CHECK(multigrid.result.multigrid_builds >= 1);
    CHECK(multigrid.result.factorizations >= 1);
    CHECK(multigrid.metrics.peak_stress == doctest::Approx(lu.metrics.peak_stress).epsilon(1e-6));
    CHECK(multigrid.result.stopped_because == lu.result.stopped_because);
}
