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
    // The first window runs on one thread, the second tries all allowed. (Starting on all
    // allowed saved a large packing's first window, but on a busy core its 20 ms took the
    // 25 × 50 bench case under 0.9 of one thread in 2 of 16 runs.)
    explicit ThreadChoice(int allowed) : allowed_(allowed < 1 ? 1 : allowed) {}

    int threads() const { return probing_ ? other() : current_; }
    int probe_interval() const { return probe_interval_; }  // windows between tries of the other count

    // Call once per step, after it, with the clock's reading (s): times the window and
    // decides at its end.
    void step_done(double now) {
        if (allowed_ == 1) return;
        if (!started_) {  // the first step's start is unknown: the first window starts after it
            started_ = true;
            window_start_ = now;
            return;
        }
        const double elapsed = now - window_start_;
        const double per_step = elapsed / double(++window_steps_);
        // A probe already well behind the count in use ends early, after a step if that took
        // a millisecond: on a busy machine its steps stall for whole time slices, and on a
        // large packing each of one thread's steps costs milliseconds. Not sooner: a probe's
        // first step wakes the other threads (tens of µs), which on a small packing's 60 µs
        // step looked behind and kept two threads from ever being taken.
        const bool behind = probing_ && elapsed >= min_probe_s && per_step > 1.5 * current_per_step_;
        // A window is 20 ms, and at least 2 steps: on large packings, whose steps take
        // milliseconds, a longer minimum made each probe the share of a short run that the
        // other count loses (8 steps of 10 ms each at 200,000 disks). Each window starts where
        // the last ended, so a switch's first step, and whatever the caller does between
        // steps, are timed too.
        if (!behind && (window_steps_ < min_window_steps || elapsed < window_s)) return;
        window_steps_ = 0;
        window_start_ = now;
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
            probe_interval_ *= 4;
        }
    }

private:
    static constexpr double window_s = 0.02, min_probe_s = 1e-3;
    static constexpr std::int64_t min_window_steps = 2;
    static constexpr int first_probe_interval = 4, last_probe_interval = 64;

    int other() const { return current_ == 1 ? allowed_ : 1; }

    const int allowed_;
    int current_ = 1;
    bool started_ = false, probing_ = false;
    std::int64_t window_steps_ = 0;
    double window_start_ = 0.0;
    double current_per_step_ = 0.0;
    int windows_since_probe_ = 0, probe_interval_ = 1;
};

}  // namespace rockdem::sim
