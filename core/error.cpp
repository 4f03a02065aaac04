// Invariant-check failure reporting.
#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace mstamp::detail {

void check_failed(const char* expr, const char* file, int line) {
    std::fprintf(stderr, "mstamp: internal error: check failed: %s at %s:%d\n", expr, file, line);
    std::abort();
}

}  // namespace mstamp::detail
