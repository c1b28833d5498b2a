#include "workbench/system/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace rockdem::workbench {

Progress::Progress(std::string name, double max_strain, bool quiet)
    : name_(std::move(name)), max_strain_(max_strain), quiet_(quiet), terminal_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), last_line_(start_) {}

void Progress::update(std::int64_t step, double strain, double stress, std::int64_t broken) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double done = std::clamp(std::abs(strain) / max_strain_, 0.0, 1.0);
    // The run may stop before max_strain (past the peak), so the ETA is an upper bound.
    const double eta = done > 0.0 ? elapsed * (1.0 - done) / done : 0.0;
    if (terminal_) {
        const int width = 30, filled = int(done * width);
        std::fprintf(stderr, "\r%s [%.*s%*s] %3.0f%%  ε %.3f ‰  σ %.3f MPa  broken %lld  ETA ≤ %.0f s ", name_.c_str(), filled,
                     "##############################", width - filled, "", done * 100.0, strain * 1e3, stress / 1e6,
                     static_cast<long long>(broken), eta);
        drew_ = true;
        return;
    }
    if (done * 10.0 >= next_tenth_ || std::chrono::duration<double>(now - last_line_).count() >= 10.0) {
        std::fprintf(stderr, "%s: step %lld, %3.0f%% of max strain, strain %.4g, stress %.4g MPa, broken %lld, %.1f s\n",
                     name_.c_str(), static_cast<long long>(step), done * 100.0, strain, stress / 1e6,
                     static_cast<long long>(broken), elapsed);
        next_tenth_ = int(done * 10.0) + 1;
        last_line_ = now;
    }
}

void Progress::finish() {
    if (drew_) std::fprintf(stderr, "\n");
}

}  // namespace rockdem::workbench
