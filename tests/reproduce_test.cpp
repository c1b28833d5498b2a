#include "workbench/studies/reproduce.h"

#include "workbench/preset/scenario.h"
#include "workbench/preset/scenario_reader.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

using namespace rockdem;
using workbench::Tolerance;
using workbench::Verdict;

namespace {

const workbench::Statement& statement(const std::string& id) {
    for (const workbench::Statement& s : workbench::paper_statements())
        if (s.id == id) return s;
    FAIL("no statement " << id);
    throw std::logic_error("unreachable");
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("reproduce: each kind of tolerance judges its bound – and a non-finite value of ours never reproduces") {
    using K = Tolerance::Kind;
    CHECK(workbench::within({K::relative, 0.01}, 3.5, 3.534));
    CHECK_FALSE(workbench::within({K::relative, 0.01}, 3.5, 3.54));
    CHECK(workbench::within({K::relative, 0.01}, -8.0, -8.07));
    CHECK(workbench::within({K::absolute, 3.0}, 20.0, 17.1));
    CHECK_FALSE(workbench::within({K::absolute, 3.0}, 20.0, 23.5));
    CHECK(workbench::within({K::at_most, 0.0}, 5.0, 0.0));
    CHECK_FALSE(workbench::within({K::at_most, 0.0}, 5.0, 5.1));
    CHECK(workbench::within({K::at_least, 0.0}, 0.0, 0.0));
    CHECK_FALSE(workbench::within({K::at_least, 0.0}, 0.0, -1e-12));
    CHECK_FALSE(workbench::within({K::absolute, 1e9}, 0.0, std::numeric_limits<double>::quiet_NaN()));
    CHECK(workbench::tolerance_text({K::relative, 0.005}, "MPa") == "±0.5 %");
    CHECK(workbench::tolerance_text({K::absolute, 3.0}, "% of peak") == "±3 % of peak");
}

TEST_CASE("reproduce: a difference is in % of the paper's value under a relative tolerance – in the unit otherwise") {
    const workbench::Judgement peak = workbench::judge(statement("s4.kimachi.peak"), 3.57);
    CHECK(peak.difference == doctest::Approx(2.0));
    CHECK(peak.verdict == Verdict::differs);
    CHECK_FALSE(peak.as_expected());
    const workbench::Judgement drop = workbench::judge(statement("s4.kimachi.drop"), 19.45);
    CHECK(drop.difference == doctest::Approx(-0.55));
    CHECK(drop.verdict == Verdict::reproduced);
    CHECK(drop.as_expected());
}

TEST_CASE("reproduce: every statement has a unique id – a paper section and a measure – every known difference a reason and a page") {
    std::set<std::string> ids;
    const std::vector<std::string>& sections = workbench::paper_sections();
    for (const workbench::Statement& s : workbench::paper_statements()) {
        CAPTURE(s.id);
        CHECK(ids.insert(s.id).second);
        CHECK(std::find(sections.begin(), sections.end(), s.section) != sections.end());
        CHECK(s.ours);
        CHECK_FALSE(s.claim.empty());
        CHECK_FALSE(s.source.empty());
        if (s.expected == Verdict::differs) {
            CHECK_FALSE(s.reason.empty());
            CHECK(std::filesystem::exists(std::filesystem::path(ROCKDEM_SOURCE_DIR) / s.doc));
        }
    }
    CHECK(ids.size() >= 40);
    for (const std::string& section : sections) {
        CAPTURE(section);
        CHECK(std::count_if(workbench::paper_statements().begin(), workbench::paper_statements().end(),
                            [&](const workbench::Statement& s) { return s.section == section; }) >= 3);
    }
}

TEST_CASE("reproduce: every experiment's preset reads with its changes – full and quick") {
    for (const workbench::Experiment& x : workbench::reproduction_experiments()) {
        CAPTURE(x.id);
        std::vector<workbench::Assignment> changes = x.changes;
        CHECK_NOTHROW(workbench::load_scenario(std::string(ROCKDEM_PRESET_DIR) + "/" + x.preset + ".json", changes));
        changes.insert(changes.end(), x.quick.begin(), x.quick.end());
        CHECK_NOTHROW(workbench::load_scenario(std::string(ROCKDEM_PRESET_DIR) + "/" + x.preset + ".json", changes));
    }
}

TEST_SUITE_END();

TEST_SUITE_BEGIN("physics");

TEST_CASE("reproduce: a micromodel whose law no longer gives the laboratory's peak and drop loses those statements") {
    const std::filesystem::path folder = std::filesystem::temp_directory_path() / "rockdem-reproduce-test";
    std::filesystem::create_directories(folder);
    const auto evidence_for = [&](const std::vector<workbench::Assignment>& changes) {
        workbench::Evidence e;
        const workbench::Scenario s = workbench::load_scenario(std::string(ROCKDEM_PRESET_DIR) + "/kimachi-sandstone-micro-traction.json", changes);
        e.runs.emplace("s4-kimachi-traction", workbench::run_into(s, folder, true));
        return e;
    };
    const auto verdict = [](const workbench::Evidence& e, const std::string& id) {
        const workbench::Statement& s = statement(id);
        return workbench::judge(s, s.ours(e)).verdict;
    };
    const workbench::Evidence as_printed = evidence_for({});
    CHECK(verdict(as_printed, "s4.kimachi.peak") == Verdict::reproduced);
    CHECK(verdict(as_printed, "s4.kimachi.drop") == Verdict::reproduced);
    CHECK(verdict(as_printed, "s4.kimachi.decline") == Verdict::reproduced);
    // Table 2 with σ_T 2 % higher, and with a softening slope steeper than E (straight to zero).
    const workbench::Evidence stronger = evidence_for({{"material.tension.strength", 3.57e6, "test"}});
    CHECK(verdict(stronger, "s4.kimachi.peak") == Verdict::differs);
    const workbench::Evidence garbled = evidence_for({{"material.tension.b2", -1e10, "test"}});
    CHECK(verdict(garbled, "s4.kimachi.drop") == Verdict::differs);
    std::filesystem::remove_all(folder);
}

TEST_SUITE_END();
