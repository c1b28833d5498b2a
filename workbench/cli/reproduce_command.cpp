// rockdem reproduce: the whole paper rerun and judged (reproduce.h), its verdicts on stdout.
#include "workbench/cli/commands.h"

#include "workbench/system/formatting.h"

#include <iostream>

namespace rockdem::workbench {

int reproduce_command(const ReproduceOptions& options) {
    if (options.list) {
        std::cout << statements_markdown();
        return 0;
    }
    const Reproduction r = reproduce(options);
    std::size_t reproduced = 0;
    std::vector<const Judgement*> unexpected;
    for (const Judgement& j : r.judgements) {
        if (j.verdict == Verdict::reproduced) ++reproduced;
        if (!j.as_expected()) unexpected.push_back(&j);
    }
    std::cout << reproduced << " of " << r.judgements.size() << " statements of the paper reproduced, " << r.judgements.size() - reproduced
              << " differ (" << format_number(r.wall_time_s, "%.0f") << " s)\n";
    for (const Judgement* j : unexpected)
        std::cout << "  " << j->statement->id << ": " << verdict_name(j->verdict) << ", expected " << verdict_name(j->statement->expected)
                  << " (paper " << format_number(j->statement->paper, "%.4g") << ", ours " << format_number(j->ours, "%.4g") << " "
                  << j->statement->unit << ")\n";
    std::cout << "report: " << (r.folder / "report.html").string() << "\n";
    if (!unexpected.empty()) {
        std::cerr << "rockdem reproduce: " << unexpected.size() << " statement(s) gave another verdict than this version's known one\n";
        return 3;
    }
    return 0;
}

}  // namespace rockdem::workbench
