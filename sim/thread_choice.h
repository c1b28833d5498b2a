// How many of its allowed threads a solver's parallel loops use, step by step, chosen by the
// measured speed: on a machine whose other cores are busy, a thread that must wait for its
// core at every barrier makes a step slower than one thread alone (issue 18: 28 steps/s on two
// threads against 6,620 on one during a compile). Results never depend on the choice (every
// sum has a fixed order), so it may follow the clock.
//
// Steps are timed in windows of at least `window_s`; the count in use is kept while it is the
// faster, and the other (one thread, or all allowed) is tried for one window now and then,
// less often each time it loses and cut short once clearly behind, so that a lost probe
// costs a few per cent at most.
#pragma once

#include <cstdint>

namespace rockdem::sim {

class ThreadChoice {
public:
    // The first window runs on one thread, the second tries all allowed.
    explicit ThreadChoice(int allowed) : allowed_(allowed < 1 ? 1 : allowed) {}

    int threads() const { return probing_ ? other() : current_; }
    int probe_interval() const { return probe_interval_; }  // windows between tries of the other count

    // Call once per step, after it, with the clock's reading (s): times the window and
    // decides at its end.
    void step_done(double now) {
        if (allowed_ == 1) return;
        if (window_steps_++ == 0) {
            window_start_ = now;
            return;
        }
        const double elapsed = now - window_start_;
        const double per_step = elapsed / double(window_steps_ - 1);
        // A probe already well behind the count in use ends early: on a busy machine its
        // steps stall for whole time slices, and each costs.
        const bool behind = probing_ && per_step > 1.5 * current_per_step_;
        // A window is 20 ms, and at least 3 steps (2 timed): on large packings, whose steps
        // take milliseconds, a longer minimum made the first window and each probe the
        // share of a short run that the other count loses (8 steps of 10 ms each at 200,000 disks).
        if (window_steps_ < min_window_steps || (elapsed < window_s && !behind)) return;
        window_steps_ = 0;
        if (!probing_) {
            current_per_step_ = per_step;
            if (++windows_since_probe_ >= probe_interval_) probing_ = true;
            return;
        }
        probing_ = false;
        windows_since_probe_ = 0;
        if (per_step < current_per_step_) {
            current_ = other();
            probe_interval_ = first_probe_interval;
        } else if (probe_interval_ < last_probe_interval) {
            probe_interval_ *= 2;
        }
    }

private:
    static constexpr double window_s = 0.02;
    static constexpr std::int64_t min_window_steps = 3;
    static constexpr int first_probe_interval = 4, last_probe_interval = 64;

    int other() const { return current_ == 1 ? allowed_ : 1; }

    const int allowed_;
    int current_ = 1;
    bool probing_ = false;
    std::int64_t window_steps_ = 0;
    double window_start_ = 0.0;
    double current_per_step_ = 0.0;
    int windows_since_probe_ = 0, probe_interval_ = 1;
};

}  // namespace rockdem::sim
