// Calibration step 1: the micromodel fitted to a curve it made itself, from elsewhere.
#include "workbench/calibration.h"

#include "paper_sets.h"
#include "workbench/micro_run.h"

#include <doctest/doctest.h>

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
    const workbench::MicroFit fit = workbench::fit_micromodel(truth, target, free);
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
    CHECK(workbench::micro_misfit(start, target) > 10.0 * fit.rms_pct_of_peak);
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
