#include "workbench/report.h"

#include "paper_sets.h"
#include "workbench/assembly_run.h"
#include "workbench/micro_run.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <regex>

using namespace rockdem;

namespace {

void check_report(const workbench::Scenario& s, const std::string& result_text) {
    const nlohmann::json result = nlohmann::json::parse(result_text);
    const std::string html = workbench::report_html(s, result, {"curve.png", "key_peak.png"});
    // Every measure in result.json appears in the report as the report formats it.
    int shown = 0;
    for (const char* key : {"young_modulus_pa", "peak_stress_pa", "strain_at_peak", "post_peak_drop_fraction", "broken_tension"}) {
        if (!result.contains(key) || !result[key].is_number()) continue;
        CAPTURE(key);
        CHECK(html.find(workbench::format_measure(key, result[key].get<double>())) != std::string::npos);
        ++shown;
    }
    CHECK(shown >= 3);
    for (const auto& [key, t] : result["targets"].items()) {
        if (!t["error_pct"].is_number()) continue;
        char error[32];
        std::snprintf(error, sizeof error, "%+.2f %%", t["error_pct"].get<double>());
        CHECK(html.find(error) != std::string::npos);
    }
    CHECK(html.find(result["provenance"]["git_commit"].get<std::string>()) != std::string::npos);
    CHECK(html.find(result["provenance"]["preset_hash"].get<std::string>()) != std::string::npos);
    // Self-contained: every link and picture names a file beside report.html.
    const std::regex reference(R"re((?:src|href)="([^"]*)")re");
    int references = 0;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), reference); it != std::sregex_iterator(); ++it, ++references) {
        const std::string target = (*it)[1];
        CHECK(target.find('/') == std::string::npos);
        CHECK(target.find("..") == std::string::npos);
    }
    CHECK(references >= 4);
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("report.html: the measures of result.json – the targets' errors – provenance – only local files") {
    const workbench::Scenario micro = test::preset("kimachi-sandstone-micro-traction");
    check_report(micro, workbench::micro_result_json(micro, workbench::run_micro(micro)));
    const workbench::Scenario lattice = test::preset("kimachi-sandstone-regular-traction", {"specimen.columns=10", "specimen.rows=20"});
    check_report(lattice, workbench::assembly_result_json(lattice, workbench::run_assembly(lattice)));
}

TEST_SUITE_END();
