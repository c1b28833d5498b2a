// `rockdem reproduce`: every experiment of the paper rerun, and each of its checkable
// statements put beside what rockdem measures, with a verdict (issue 20). A statement carries
// the verdict this version of rockdem is known to give and, where that is "differs", why: a
// verdict that departs from it is a regression (or a fix) and makes the command fail.
#pragma once

#include "workbench/run/micro_run.h"
#include "workbench/studies/sweep.h"
#include "workbench/studies/upscaling.h"

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

// How our number is judged against the paper's.
struct Tolerance {
    enum class Kind {
        relative,  // |ours − paper| ≤ value × |paper|
        absolute,  // |ours − paper| ≤ value, in the statement's unit
        at_most,   // ours ≤ paper + value
        at_least,  // ours ≥ paper − value
    };
    Kind kind = Kind::relative;
    double value = 0.0;
};
bool within(const Tolerance& tolerance, double paper, double ours);
std::string tolerance_text(const Tolerance& tolerance, const std::string& unit);  // "±1 %", "±3 %", "≤ 7 %"

enum class Verdict { reproduced, differs };
const char* verdict_name(Verdict v);  // "reproduced", "differs"

// One experiment of the paper: a bundled preset with changes, run into runs/<id>/.
struct Experiment {
    std::string id, section, title, preset;
    std::vector<Assignment> changes;  // the full reproduction's
    std::vector<Assignment> quick;    // --quick: applied after `changes`
};

// What the reproduction measured.
struct Evidence {
    std::map<std::string, RunOutcome> runs;                     // by experiment id
    std::map<std::string, std::vector<MicroRun>> families;      // §3: each family's members, by family name
    std::map<std::string, double> porosity;                     // by experiment id
    std::optional<ScalingStudy> scaling;                        // §5, on the §7 packing
    double scaling_micro_modulus = 0.0, scaling_micro_peak = 0.0;
    std::optional<Scenario> micro_law, square_law;              // §5: table 1's micromodel and its exact conversion to the square packing
    const RunOutcome& run(const std::string& id) const;         // throws naming a run that did not happen
};

struct Statement {
    std::string id, section;
    std::string claim;   // the paper's words, briefly
    std::string source;  // its table, figure or equation
    std::string quantity, unit;  // what is compared, in the unit both values are given in
    double paper = 0.0;          // the value the statement gives or implies
    Tolerance tolerance;
    std::function<double(const Evidence&)> ours;
    Verdict expected = Verdict::reproduced;
    std::string reason;  // with expected == differs: why, briefly
    std::string doc;     // the page that explains it, relative to the repository root
};

struct Judgement {
    const Statement* statement = nullptr;
    double ours = 0.0;
    double difference = 0.0;  // ours − paper, in % of the paper's value for a relative tolerance, else in the unit
    Verdict verdict = Verdict::differs;
    bool as_expected() const { return verdict == statement->expected; }
};
Judgement judge(const Statement& statement, double ours);

// The paper's experiments and statements, in the paper's order.
const std::vector<Experiment>& reproduction_experiments();
const std::vector<Statement>& paper_statements();
const std::vector<std::string>& paper_sections();  // "§3 …", in order; every statement's section is one

// The statements as a Markdown table (docs/reproduction.md; `rockdem reproduce --list`).
std::string statements_markdown();

struct ReproduceOptions {
    std::string out = "out/reproduce";
    bool quick = false, force = false, quiet = false;
    bool list = false;  // print statements_markdown() and run nothing
    int threads = 0;  // 0: every core (results do not depend on it)
};
struct Reproduction {
    std::filesystem::path folder;
    std::vector<Judgement> judgements;  // in paper_statements()'s order
    double wall_time_s = 0.0;
};
// Runs every experiment into options.out and writes the report (progress on stderr unless quiet).
Reproduction reproduce(const ReproduceOptions& options);

// report.html, reproduction.csv and the figures into `folder` (reproduce_report.cpp).
void write_reproduction(const std::filesystem::path& folder, const Evidence& evidence, const std::vector<Judgement>& judgements,
                        bool quick, double wall_time_s);

}  // namespace rockdem::workbench
