// Progress of a run on stderr: a live bar with strain, stress, broken contacts and an ETA on
// a terminal; a plain line every tenth of the way (and at least every 10 s) otherwise, for
// CI and logs; nothing with --quiet. stdout stays for results.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace rockdem::workbench {

class Progress {
public:
    Progress(std::string name, double max_strain, bool quiet);
    void update(std::int64_t step, double strain, double stress, std::int64_t broken);
    void finish();

private:
    std::string name_;
    double max_strain_;
    bool quiet_, terminal_;
    std::chrono::steady_clock::time_point start_, last_line_;
    int next_tenth_ = 1;
    bool drew_ = false;
};

}  // namespace rockdem::workbench
