// A reproducible uniform number from two integers, shared by the synthetic test scenes and the
// benchmarks' river (no library distribution, so every platform makes the same points).
#pragma once

#include <cstdint>

namespace mstamp::test {

/// A uniform number in [0, 1) from two integers (a SplitMix64-style finaliser).
inline double hash01(uint64_t a, uint64_t b) {
    uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull);
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBull;
    x ^= x >> 33;
    return double(x >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace mstamp::test
