#include "workbench/output/report.h"

#include "paper_sets.h"
#include "workbench/run/assembly_run.h"
#include "workbench/run/micro_run.h"
#include "workbench/run/assembly_summary.h"
#include "workbench/output/assembly_outputs.h"
#include "workbench/output/micro_outputs.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <string>

using namespace rockdem;

namespace {

// The report and result.json are written from the same typed summary: every measure of one
// appears in the other, as the report formats it.
void check_report(const workbench::Scenario& s, const workbench::RunSummary& summary, const std::string& result_text) {
    const nlohmann::json result = nlohmann::json::parse(result_text);
    const std::string html = workbench::report_html(s, summary, {"curve.png", "key_peak.png"});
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
    int references = 0;
    for (const std::string attribute : {" src=\"", " href=\""}) {
        for (std::size_t at = html.find(attribute); at != std::string::npos; at = html.find(attribute, at + 1), ++references) {
            const std::size_t from = at + attribute.size();
            const std::string target = html.substr(from, html.find('"', from) - from);
            CAPTURE(target);
            CHECK(target.find('/') == std::string::npos);
            CHECK(target.find("..") == std::string::npos);
        }
    }
    CHECK(references >= 4);
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("report.html: the measures of result.json – the targets' errors – provenance – only local files") {
    const workbench::Scenario micro = test::preset("kimachi-sandstone-micro-traction");
    const workbench::MicroRun micro_run = workbench::run_micro(micro);
    const workbench::RunSummary micro_summary = workbench::summarize(micro, micro_run);
    check_report(micro, micro_summary, workbench::micro_result_json(micro, micro_run, micro_summary));
    const workbench::Scenario lattice = test::preset("kimachi-sandstone-regular-traction", {"specimen.columns=10", "specimen.rows=20"});
    const workbench::AssemblyRun lattice_run = workbench::run_assembly(lattice);
    const workbench::RunSummary lattice_summary = workbench::summarize(lattice, lattice_run);
    check_report(lattice, lattice_summary, workbench::assembly_result_json(lattice, lattice_run, lattice_summary));
}

TEST_SUITE_END();
