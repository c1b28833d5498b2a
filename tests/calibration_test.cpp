// Calibration step 1: the micromodel fitted to a curve it made itself, from elsewhere.
#include "workbench/studies/calibration.h"

#include "paper_sets.h"
#include "workbench/run/micro_run.h"
#include "workbench/preset/scenario_reader.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace rockdem;

TEST_SUITE_BEGIN("physics");

TEST_CASE("micromodel calibration: a synthetic Kimachi curve gives back E and sigma_T within 1 % – the curve within 2 % of peak") {
    const workbench::Scenario truth = test::preset("kimachi-sandstone-micro-traction");
    const sim::ContactParams& p = truth.material.contact;
    // The "laboratory" curve: the true model sampled every 0.01 ‰ up to 2 ‰.
    std::vector<workbench::CurvePoint> target;
    {
        const workbench::Scenario run = workbench::assigned(truth, {{"test.max_strain", 0.002, "test"}, {"test.stop_fraction", 0, "test"}});
        const auto rows = workbench::run_micro(run).curves.front().rows;
        std::size_t k = 1;
        for (double e = 1e-5; e <= 0.002; e += 1e-5) {
            while (k + 1 < rows.size() && rows[k].strain < e) ++k;
            const double w = (e - rows[k - 1].strain) / (rows[k].strain - rows[k - 1].strain);
            target.push_back({e, rows[k - 1].stress + w * (rows[k].stress - rows[k - 1].stress)});
        }
    }
    const std::vector<workbench::FreeParameter> free = {
        {"material.normal_modulus", 1.2 * p.normal_modulus, 0.6 * p.normal_modulus, 1.6 * p.normal_modulus},
        {"material.tension.strength", 0.85 * p.tension_strength, 0.6 * p.tension_strength, 1.6 * p.tension_strength},
        {"material.tension.b2", 0.6 * p.tension.b2, 1.6 * p.tension.b2, 0.0},
    };
    const workbench::ModelFit fit = workbench::fit_model(truth, target, free);
    MESSAGE("fit: E " << fit.values[0] / p.normal_modulus << ", sigma_T " << fit.values[1] / p.tension_strength << ", b2 "
                      << fit.values[2] / p.tension.b2 << " of the truth; RMS " << fit.rms_pct_of_peak << " % of peak; "
                      << fit.evaluations << " evaluations in " << fit.wall_time_s << " s");
    CHECK(std::abs(fit.values[0] / p.normal_modulus - 1.0) < 0.01);
    CHECK(std::abs(fit.values[1] / p.tension_strength - 1.0) < 0.01);
    CHECK(fit.rms_pct_of_peak < 2.0);
    CHECK(fit.fitted_stress.size() == target.size());
    // The start was off: the fit did the work.
    const workbench::Scenario start = workbench::assigned(
        truth, {{free[0].path, free[0].start, "test"}, {free[1].path, free[1].start, "test"}, {free[2].path, free[2].start, "test"},
                {"test.max_strain", 0.002, "test"}, {"test.stop_fraction", 0, "test"}});
    CHECK(workbench::model_misfit(start, target) > 10.0 * fit.rms_pct_of_peak);
}

TEST_CASE("calibration curves: strains move one way – increasing for traction and decreasing for compression") {
    const std::string file = (std::filesystem::temp_directory_path() / "rockdem-test-curve-direction.csv").string();
    const auto write = [&](const std::string& text) {
        std::ofstream(file) << text;
    };
    write("strain,stress_pa\n0,0\n-1e-4,-1e6\n-2e-4,-2e6\n");
    CHECK(workbench::read_curve_csv(file).back().strain == doctest::Approx(-2e-4));
    write("strain,stress_pa\n0,0\n1e-4,1e6\n5e-5,2e6\n");
    CHECK_THROWS_WITH(workbench::read_curve_csv(file), doctest::Contains("line 4: expected the strain to keep increasing, found 5e-05 after 0.0001"));
    write("strain,stress_pa\n-1e-4,-1e6\n0,0\n");
    CHECK_THROWS_WITH(workbench::read_curve_csv(file), doctest::Contains("line 3: expected the strain to keep decreasing"));
    std::remove(file.c_str());
}

TEST_SUITE_END();

namespace {

// A "laboratory" curve: the micromodel of `rock` sampled at 400 strains up to `to` × its peak's strain.
std::vector<workbench::CurvePoint> synthetic_curve(const workbench::Scenario& rock, double to) {
    const double peak_strain = rock.material.contact.tension_strength / rock.material.contact.normal_modulus;
    const workbench::Scenario run = workbench::assigned(rock, {{"test.max_strain", to * peak_strain, "test"}, {"test.stop_fraction", 0, "test"}});
    const auto rows = workbench::run_micro(run).curves.front().rows;
    std::vector<workbench::CurvePoint> target;
    std::size_t k = 1;
    for (int n = 1; n <= 400; ++n) {
        const double e = to * peak_strain * n / 400.0;
        while (k + 1 < rows.size() && rows[k].strain < e) ++k;
        const double w = (e - rows[k - 1].strain) / (rows[k].strain - rows[k - 1].strain);
        target.push_back({e, rows[k - 1].stress + w * (rows[k].stress - rows[k - 1].stress)});
    }
    return target;
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("calibration: a fitted value on its bound is a warning that names the parameter – the bound – and the way out") {
    const std::vector<workbench::FreeParameter> free = {{"material.normal_modulus", 5e9, 2.5e9, 1e10}, {"material.tension.b4", -5000, -10000, -2500}};
    CHECK(workbench::bound_warnings(free, {6e9, -4000}).empty());
    const std::vector<std::string> w = workbench::bound_warnings(free, {1e10, -9999.99});
    REQUIRE(w.size() == 2);
    CHECK(w[0] == "material.normal_modulus ended on its upper bound 1e+10 (bounds 2.5e+09:1e+10): the best fit may lie beyond it; widen it "
                  "with --free material.normal_modulus=LOW:HIGH");
    CHECK(w[1].find("material.tension.b4 ended on its lower bound -10000") == 0);
    CHECK(workbench::optimizer_named("sbplx") == workbench::Optimizer::sbplx);
    CHECK_THROWS_WITH(workbench::optimizer_named("newton"), doctest::Contains("expected all, nelder_mead, bobyqa or sbplx"));
}

TEST_CASE("joint calibration targets: a traction and a compression section of one metrics file – each refused with its place") {
    const std::vector<workbench::MetricTarget> joint =
        workbench::read_metric_targets(std::string(ROCKDEM_SOURCE_DIR) + "/tests/data/kimachi-joint-laboratory-metrics.json");
    REQUIRE(joint.size() == 5);
    CHECK(joint[3].label() == "compression.peak_stress_pa");
    CHECK(joint[3].value == 32e6);
    CHECK(joint[0].test == "traction");
    const std::string file = (std::filesystem::temp_directory_path() / "rockdem-test-joint-metrics.json").string();
    std::ofstream(file) << R"({"compression": {"peak_stres_pa": 3e7}})";
    CHECK_THROWS_WITH(workbench::read_metric_targets(file), doctest::Contains("compression.peak_stres_pa: expected one of"));
    std::ofstream(file) << R"({"compression": 3e7})";
    CHECK_THROWS_WITH(workbench::read_metric_targets(file), doctest::Contains("compression: expected an object of result.json keys"));
    std::remove(file.c_str());
    // The other branch joins the default free parameters.
    const workbench::Scenario kimachi = test::preset("kimachi-sandstone-micro-traction");
    const std::vector<std::string> paths = workbench::default_free_paths(kimachi, joint);
    CHECK(std::find(paths.begin(), paths.end(), "material.compression.strength") != paths.end());
    CHECK(workbench::default_free_paths(kimachi).size() == 5);
}

TEST_SUITE_END();

TEST_SUITE_BEGIN("physics_slow");

TEST_CASE("calibration finds any rock: three synthetic rocks far from the base preset (E 1-60 GPa – strengths 0.5-20 MPa – other b4) fit within 1 % of peak") {
    const workbench::Scenario kimachi = test::preset("kimachi-sandstone-micro-traction");
    struct Rock {
        double modulus, strength, b2_factor, b4;
    };
    // Kimachi's law with its stresses and strains moved, and its softening (b2) and drop (b4) changed.
    const Rock rocks[] = {{1e9, 0.5e6, 1.5, -3000.0}, {20e9, 8e6, 0.7, -8000.0}, {60e9, 20e6, 1.3, -1500.0}};
    for (const Rock& rock : rocks) {
        const double s = rock.strength / 3.5e6, r = rock.modulus / 4.9e9;
        const workbench::Scenario truth = workbench::assigned(
            kimachi, {{"material.normal_modulus", rock.modulus, "test"}, {"material.tangential_modulus", 1.8e9 * r, "test"},
                      {"material.tension.strength", rock.strength, "test"}, {"material.tension.b1", 2.7e6 * s, "test"},
                      {"material.tension.b3", -2.7e6 * s, "test"}, {"material.tension.b2", -4.695e8 * r * rock.b2_factor, "test"},
                      {"material.tension.b4", rock.b4, "test"}, {"material.normal_cutoff", 2.5e-5 * s / r, "test"},
                      {"material.tangential_cutoff", 2.5e-6 * s / r, "test"}});
        const std::vector<workbench::CurvePoint> target = synthetic_curve(truth, 4.0);
        // As `rockdem calibrate presets/kimachi-sandstone-micro-traction.json --target-curve …` does.
        const workbench::Scenario start = workbench::scaled_to_data(kimachi, workbench::start_from_data(target, {}));
        const std::vector<workbench::FreeParameter> free = workbench::free_parameters(start, {});
        CAPTURE(rock.modulus);
        // The default search (Nelder–Mead, BOBYQA and Sbplx each alone stall on one of these rocks:
        // docs/calibration.md has the figures).
        const workbench::ModelFit fit = workbench::fit_model(start, target, free);
        MESSAGE("E " << rock.modulus / 1e9 << " GPa, strength " << rock.strength / 1e6 << " MPa, b4 " << rock.b4 << ": RMS "
                     << fit.rms_pct_of_peak << " % of peak, " << fit.evaluations << " evaluations, " << fit.wall_time_s << " s; E "
                     << fit.values[0] / rock.modulus << ", strength " << fit.values[1] / rock.strength << " of the truth");
        CHECK(fit.rms_pct_of_peak < 1.0);
        CHECK(workbench::bound_warnings(free, fit.values).empty());
    }
}

TEST_SUITE_END();
