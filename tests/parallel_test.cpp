#include "sim/support/parallel.h"

#include <doctest/doctest.h>

#include <chrono>
#include <thread>
#include <utility>
#include <vector>

using namespace rockdem::sim;

namespace {

using Ranges = std::vector<std::pair<std::int64_t, std::int64_t>>;

// The ranges a loop over [0, n) was cut into, in the order its reduction merged them.
Ranges ranges_of(std::int64_t n, int threads) {
    return parallel_reduce(
        n, threads, [](std::int64_t first, std::int64_t last) { return Ranges{{first, last}}; },
        [](Ranges a, const Ranges& b) {
            a.insert(a.end(), b.begin(), b.end());
            return a;
        });
}

std::int64_t sum_of_squares(std::int64_t n, int threads) {
    return parallel_reduce(
        n, threads,
        [](std::int64_t first, std::int64_t last) {
            std::int64_t s = 0;
            for (std::int64_t k = first; k < last; ++k) s += k * k;
            return s;
        },
        [](std::int64_t a, std::int64_t b) { return a + b; });
}

constexpr std::int64_t exact_sum_of_squares(std::int64_t n) { return (n - 1) * n * (2 * n - 1) / 6; }

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("parallel loops: contiguous ranges, one per thread, merged in order – every index covered once") {
    for (const std::int64_t n : {0, 1, 2, 5, 1000, 100003})
        for (const int threads : {1, 2, 3, 7, 12}) {  // 12: more ranges than parallel_reduce holds on the stack
            CAPTURE(n);
            CAPTURE(threads);
            const Ranges r = ranges_of(n, threads);
            REQUIRE(!r.empty());
            CHECK(std::int64_t(r.size()) == std::max<std::int64_t>(1, std::min<std::int64_t>(threads, n)));
            CHECK(r.front().first == 0);
            CHECK(r.back().second == n);
            for (std::size_t k = 1; k < r.size(); ++k) CHECK(r[k].first == r[k - 1].second);
            CHECK(sum_of_squares(n, threads) == exact_sum_of_squares(n));
        }
}

TEST_CASE("parallel loops: a loop inside a loop, loops from two threads at once, and workers woken from sleep") {
    // Inside a loop the inner one runs on the thread that meets it.
    std::vector<std::int64_t> inner(4, 0);
    parallel_for(4, 2, [&](std::int64_t first, std::int64_t last) {
        for (std::int64_t k = first; k < last; ++k) inner[std::size_t(k)] = sum_of_squares(1000 + k, 2);
    });
    for (std::int64_t k = 0; k < 4; ++k) CHECK(inner[std::size_t(k)] == exact_sum_of_squares(1000 + k));

    // Two threads' loops at once: one has the pool, the other runs its parts itself.
    std::vector<int> wrong(2, 0);
    std::vector<std::thread> callers;
    for (int t = 0; t < 2; ++t)
        callers.emplace_back([&wrong, t] {
            for (std::int64_t round = 0; round < 300; ++round) wrong[std::size_t(t)] += sum_of_squares(5000 + round, 2) != exact_sum_of_squares(5000 + round);
        });
    for (std::thread& c : callers) c.join();
    CHECK(wrong[0] == 0);
    CHECK(wrong[1] == 0);

    // A pause longer than a worker's spin: it sleeps in the kernel and must be woken.
    for (int round = 0; round < 20; ++round) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        CHECK(sum_of_squares(777, 3) == exact_sum_of_squares(777));
    }
}

TEST_SUITE_END();
