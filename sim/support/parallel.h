// The solvers' parallel loops, on rockdem's own pool of worker threads rather than OpenMP's:
// libgomp's idle threads spin for about 300,000 iterations after every loop, and on a machine
// whose other cores are busy a spinning thread keeps its core's time slice from the thread
// that has work (issue 18: two threads at 0.65 of one, median, with a busy loop on the other
// core). libgomp reads its spin count from the environment before `main`, so the program
// cannot lower it. Here a worker spins for a bounded time (about 50 µs, enough to bridge the
// serial stretches between a step's loops) and then sleeps in the kernel until woken.
//
// A loop over [0, n) is cut into contiguous ranges, one per thread, the caller taking the
// first. Reductions are merged in range order, so a result depends only on the ranges' sums,
// and the loops' bodies keep every sum per contact or per disk in a fixed order (results are
// bitwise identical on any number of threads).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace rockdem::sim {

namespace detail {
// Runs call(context, part) for part 0 .. parts − 1, part 0 on the calling thread, and returns
// when all have. Where the pool is already running a loop (another thread's, or one that
// encloses this call) the parts run one after another on the calling thread.
void run_parts(int parts, void (*call)(const void* context, int part), const void* context);

inline int part_count(std::int64_t n, int threads) { return int(std::max<std::int64_t>(1, std::min<std::int64_t>(threads, n))); }
inline std::int64_t part_begin(std::int64_t n, int parts, int part) { return n * part / parts; }

// part(k) for k = 0 .. parts − 1, on as many threads.
template <class Part>
void for_each_part(int parts, const Part& part) {
    run_parts(parts, [](const void* context, int k) { (*static_cast<const Part*>(context))(k); }, &part);
}
}  // namespace detail

// body(begin, end) over `threads` contiguous ranges of [0, n).
template <class Body>
void parallel_for(std::int64_t n, int threads, const Body& body) {
    const int parts = detail::part_count(n, threads);
    if (parts == 1) {
        body(std::int64_t(0), n);
        return;
    }
    detail::for_each_part(parts, [&](int part) { body(detail::part_begin(n, parts, part), detail::part_begin(n, parts, part + 1)); });
}

// merge(merge(body(range 0), body(range 1)), …): body(begin, end) returns its range's value.
template <class Body, class Merge>
auto parallel_reduce(std::int64_t n, int threads, const Body& body, const Merge& merge) {
    using Value = decltype(body(std::int64_t(0), std::int64_t(0)));
    const int parts = detail::part_count(n, threads);
    if (parts == 1) return body(std::int64_t(0), n);
    // The ranges' values on the stack up to 8 threads: the solvers reduce twice a step.
    constexpr int on_stack = 8;
    Value stack_values[on_stack];
    std::vector<Value> heap_values(parts > on_stack ? std::size_t(parts) : 0);
    Value* values = parts > on_stack ? heap_values.data() : stack_values;
    detail::for_each_part(parts, [&](int part) { values[part] = body(detail::part_begin(n, parts, part), detail::part_begin(n, parts, part + 1)); });
    Value total = values[0];
    for (int part = 1; part < parts; ++part) total = merge(total, values[part]);
    return total;
}

}  // namespace rockdem::sim
