// Invariant checks of the DEM core (style.md, "three error channels"): bad input is refused at
// the workbench's edge with its file and field; a broken invariant here is a bug, stopped where
// it happens. On in the sanitizer build (ROCKDEM_CHECKS), compiled out elsewhere: the hot loops
// pay nothing and the bytes of a run are the same.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace rockdem::sim {

[[noreturn]] inline void invariant_broken(const char* condition, const char* what, const char* file, int line) {
    std::fprintf(stderr, "%s:%d: rockdem invariant broken: %s (%s)\n", file, line, what, condition);
    std::abort();
}

}  // namespace rockdem::sim

#ifdef ROCKDEM_CHECKS
#define ROCKDEM_CHECK(condition, what) \
    ((condition) ? void(0) : ::rockdem::sim::invariant_broken(#condition, what, __FILE__, __LINE__))
#else
#define ROCKDEM_CHECK(condition, what) void(0)
#endif
