// Counter-based random numbers: the same value for a (seed, index) pair in any thread order.
#pragma once

#include <cstdint>

namespace mstamp::sim {

/// SplitMix64 finaliser of seed and index (Steele, Lea, Flood 2014).
inline uint64_t hash64(uint64_t seed, uint64_t index) {
    uint64_t z = seed * 0x9E3779B97F4A7C15ull + index + 0x632BE59BD9B4E019ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/// A uniform float in [-1, 1) for (seed, index, channel).
inline float signed_unit(uint64_t seed, uint64_t index, uint32_t channel) {
    const uint64_t h = hash64(seed ^ (uint64_t(channel) << 56), index);
    return float(double(h >> 11) * (2.0 / 9007199254740992.0) - 1.0);
}

}  // namespace mstamp::sim
