#include "sim/lab/micromodel.h"

#include "paper_sets.h"
#include "workbench/run/micro_run.h"
#include "workbench/preset/scenario_reader.h"
#include "workbench/output/micro_outputs.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace rockdem;
using rockdem::test::preset;

namespace {

workbench::MicroRun run(const std::string& name, const std::vector<std::string>& overrides = {}) {
    return workbench::run_micro(preset(name, overrides));
}

// Linear interpolation of a monotone-in-strain stretch of a curve (loading sense).
double stress_at(const std::vector<sim::MicroRow>& rows, double strain, double sign) {
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const double a = sign * rows[i - 1].strain, b = sign * rows[i].strain;
        if (strain >= a && strain <= b && b > a) {
            const double t = (strain - a) / (b - a);
            return sign * (rows[i - 1].stress + t * (rows[i].stress - rows[i - 1].stress));
        }
    }
    return sign * rows.back().stress;
}

// Largest difference between a curve and the same curve at half the strain step, as a
// fraction of peak, at the coarse curve's points (the drop included).
double step_dependence(const std::string& name, double sign) {
    const workbench::Scenario coarse_s = preset(name);
    const double step = coarse_s.test.protocol.strain_increment;
    const auto coarse = workbench::run_micro(coarse_s).curves.front();
    const auto fine = run(name, {"test.strain_increment=" + nlohmann::json(step / 2).dump()}).curves.front();
    double worst = 0.0;
    for (std::size_t i = 1; i < coarse.rows.size(); ++i) {
        const double e = sign * coarse.rows[i].strain;
        worst = std::max(worst, std::abs(sign * coarse.rows[i].stress - stress_at(fine.rows, e, sign)));
    }
    return worst / coarse.metrics.peak_stress;
}

}  // namespace

TEST_SUITE_BEGIN("physics");

TEST_CASE("the micromodel stops with a diagnosis where a step cannot move it – never spins (issue 19's radius 1e200)") {
    // Below the registry's ranges (rockdem refuses radius 1e200): sim itself must not hang.
    const workbench::Scenario s = preset("akiyoshi-marble-micro-compression");
    sim::MicroSpecimen huge;
    huge.radius_i = huge.radius_j = 1e200;
    huge.thickness = s.specimen.thickness;
    try {
        sim::run_micromodel(s.material.contact, huge, s.test.protocol);
        FAIL("ran");
    } catch (const std::runtime_error& e) {
        const std::string message = e.what();
        MESSAGE(message);
        CHECK((message.find("made no progress") != std::string::npos || message.find("went non-finite") != std::string::npos));
    }
}

TEST_CASE("Kimachi micro traction: peak 3.5 MPa – sudden drop to 20 % of peak") {
    const auto c = run("kimachi-sandstone-micro-traction").curves.front();
    CHECK(c.metrics.peak_stress == doctest::Approx(3.5e6).epsilon(0.005));
    REQUIRE(c.metrics.drop_fraction);
    CHECK(std::abs(*c.metrics.drop_fraction - 0.20) <= 0.02);
    CHECK(*c.metrics.young_modulus == doctest::Approx(4.9e9).epsilon(1e-9));
}

TEST_CASE("Tako micro traction: peak 3.0 MPa – sudden drop to 23 % of peak") {
    const auto c = run("tako-sandstone-micro-traction").curves.front();
    CHECK(c.metrics.peak_stress == doctest::Approx(3.0e6).epsilon(0.005));
    REQUIRE(c.metrics.drop_fraction);
    CHECK(std::abs(*c.metrics.drop_fraction - 0.23) <= 0.02);
}

TEST_CASE("Akiyoshi micro traction: residual (sigma_T + b3)/sigma_T = 5.8 % before the cut-off") {
    const workbench::Scenario s = preset("akiyoshi-marble-micro-traction", {"test.max_strain=0.3", "test.strain_increment=1e-5"});
    const auto c = workbench::run_micro(s).curves.front();
    const sim::ContactParams& p = s.material.contact;
    const double formula = (p.tension_strength + p.tension.b3) / p.tension_strength;
    CHECK(formula == doctest::Approx(0.0577).epsilon(0.001));
    // The contact breaks at the traction cut-off g_n,crit; the row before it holds the residual.
    auto broken = std::find_if(c.rows.begin(), c.rows.end(), [](const sim::MicroRow& r) { return r.mode != sim::ContactMode::bonded; });
    REQUIRE(broken != c.rows.end());
    CHECK(broken->normal_strain * 2 * s.specimen.radius > p.normal_cutoff);
    const double residual = (broken - 1)->stress / c.metrics.peak_stress;
    CHECK(std::abs(residual - 0.058) <= 0.005);
    CHECK(residual == doctest::Approx(formula).epsilon(1e-3));
    CHECK(broken->stress == 0.0);
}

TEST_CASE("Akiyoshi micro compression: peak 67 MPa – post-peak slope E b2/(E + b2)") {
    const workbench::Scenario s = preset("akiyoshi-marble-micro-compression");
    const auto c = workbench::run_micro(s).curves.front();
    const double e = s.material.contact.normal_modulus, b2 = s.material.contact.compression.b2;
    CHECK(c.metrics.peak_stress == doctest::Approx(67e6).epsilon(0.005));
    REQUIRE(c.metrics.post_peak_slope);
    CHECK(*c.metrics.post_peak_slope == doctest::Approx(e * b2 / (e + b2)).epsilon(0.01));
    CHECK(c.rows.back().stress < 0.0);  // compression is negative in the tension-positive convention
}

TEST_CASE("shear at constant p: yield at n(p) = eta (c + p) – Coulomb sliding at eta p after g_t – crit") {
    const workbench::Scenario s = preset("kimachi-sandstone-micro-shear");
    const workbench::MicroRun r = workbench::run_micro(s);
    const sim::ContactParams& p = s.material.contact;
    REQUIRE(r.curves.size() == s.test.normal_stresses.size());
    for (const auto& c : r.curves) {
        CAPTURE(c.normal_stress);
        // Normal stress held at −p throughout.
        for (std::size_t i = 1; i < c.rows.size(); ++i) REQUIRE(c.rows[i].normal_stress == doctest::Approx(-c.normal_stress).scale(1.0));
        auto first_plastic = std::find_if(c.rows.begin(), c.rows.end(), [](const sim::MicroRow& row) { return row.events & sim::event_yield_shear; });
        REQUIRE(first_plastic != c.rows.end());
        CHECK(std::abs((first_plastic - 1)->stress) == doctest::Approx(sim::shear_limit(p, -c.normal_stress)).epsilon(0.005));
        CHECK(c.rows.back().mode == sim::ContactMode::broken_shear);
        CHECK(std::abs(c.rows.back().stress) == doctest::Approx(p.friction * c.normal_stress).epsilon(1e-9).scale(1.0));
    }
}

TEST_CASE("cyclic traction: elastic unloading with slope E – plastic strain kept – reloading rejoins the curve") {
    const workbench::Scenario s = preset("akiyoshi-marble-micro-cyclic-traction");
    const auto rows = workbench::run_micro(s).curves.front().rows;
    const double e = s.material.contact.normal_modulus;
    int unloading_steps = 0, zero_force_points = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const bool unloading = rows[i].normal_strain < rows[i - 1].normal_strain;
        if (!unloading) continue;
        ++unloading_steps;
        const double slope = (rows[i].stress - rows[i - 1].stress) / (rows[i].strain - rows[i - 1].strain);
        CHECK(slope == doctest::Approx(e).epsilon(1e-6));
        CHECK(rows[i].normal_plastic_strain == rows[i - 1].normal_plastic_strain);  // kept on unloading
        if (rows[i].stress == 0.0) {
            ++zero_force_points;
            CHECK(rows[i].normal_strain == doctest::Approx(rows[i].normal_plastic_strain).epsilon(1e-12));
            CHECK(rows[i].normal_plastic_strain > 0.0);
        }
    }
    CHECK(unloading_steps > 50);
    CHECK(zero_force_points == int(s.test.protocol.unload_at_strains.size()));
    // After each reload the curve is the monotonic one.
    const auto monotonic = run("akiyoshi-marble-micro-traction").curves.front().rows;
    CHECK(rows.back().stress == doctest::Approx(stress_at(monotonic, rows.back().strain, 1.0)).epsilon(1e-6));
}

TEST_CASE("curves do not depend on the strain step beyond 0.5 % of peak") {
    CHECK(step_dependence("kimachi-sandstone-micro-traction", 1.0) < 0.005);
    CHECK(step_dependence("tako-sandstone-micro-traction", 1.0) < 0.005);
    CHECK(step_dependence("akiyoshi-marble-micro-traction", 1.0) < 0.005);
    CHECK(step_dependence("akiyoshi-marble-micro-compression", -1.0) < 0.005);
}

TEST_CASE("sensitivity families behave as paper §3 says – and are written one CSV per family") {
    const workbench::Scenario base = preset("ideal-material-micro-sensitivity");
    REQUIRE(base.test.families.size() == 3);
    const auto final_stress = [&](const workbench::Family& f, std::size_t m) {
        return -workbench::run_micro(workbench::member_scenario(base, f, f.members[m])).curves.front().rows.back().stress;
    };
    const workbench::Family& b1 = base.test.families[1];
    const workbench::Family& b4 = base.test.families[2];
    // b4 = 0: elastic–perfectly plastic at the strength; b1 = |b3| up: lower residual strength.
    CHECK(final_stress(b4, 0) == doctest::Approx(base.material.contact.compression_strength).epsilon(1e-9));
    for (std::size_t m = 1; m < b1.members.size(); ++m) CHECK(final_stress(b1, m) < final_stress(b1, m - 1));
    // b4 = −9000 is more brittle than b4 = −500: 0.5 ‰ past the peak it has lost more strength,
    // and only it drops suddenly (E + H'(0) = E + b1 b4 < 0).
    const auto curve = [&](std::size_t m) {
        return workbench::run_micro(workbench::member_scenario(base, b4, b4.members[m])).curves.front();
    };
    const auto ductile = curve(1), brittle = curve(4);
    const auto after_peak = [](const workbench::MicroCurve& c) {
        return stress_at(c.rows, c.metrics.strain_at_peak + 5e-4, -1.0) / c.metrics.peak_stress;
    };
    CHECK(after_peak(brittle) < after_peak(ductile));
    CHECK(brittle.metrics.drop_fraction.has_value());
    CHECK_FALSE(ductile.metrics.drop_fraction.has_value());

    // One folder per process: test runs of two builds may run at once.
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / ("rockdem-sensitivity-test-" + std::to_string(::getpid()));
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    workbench::write_micro_outputs(base, workbench::run_micro(base), folder);
    for (const char* name : {"b2", "b1", "b4"}) {
        std::ifstream family(folder / (std::string("family_") + name + ".csv"));
        std::string header;
        std::getline(family, header);
        CHECK(std::count(header.begin(), header.end(), ',') == 5);  // strain + 5 members
        std::ifstream surface(folder / (std::string("surface_") + name + ".csv"));
        std::size_t lines = 0;
        for (std::string line; std::getline(surface, line);) ++lines;
        CHECK(lines == 1 + 41 * 101);
    }
    std::filesystem::remove_all(folder);
}

TEST_SUITE_END();
