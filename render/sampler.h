// Deterministic low-discrepancy samples per (seed, pixel, sample index, dimension).
#pragma once

#include <array>
#include <cstdint>

#include "render/math.h"

namespace mstamp::render {

namespace detail {
/// Sobol dimension 1: XOR of its direction numbers for each byte value at each byte position.
extern const std::array<std::array<uint32_t, 256>, 4> kSobolDimension1Bytes;
/// The same, bit-reversed on both sides: XORing entry [k][byte k of u] over k gives
/// reverse(sobol(reverse(u))), dimension 1 of an index the sampler holds reversed.
extern const std::array<std::array<uint32_t, 256>, 4> kSobolDimension1ReversedBytes;

inline uint32_t reverse_bits(uint32_t x) {
    x = __builtin_bswap32(x);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    return ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
}

// Laine–Karras style permutation with Burley's constants: each bit is flipped by a function of
// the bits below it, which on reversed bits is a nested uniform (Owen) scramble.
inline uint32_t laine_karras(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// 24 significant bits so the result is strictly below 1.
inline float to_unit(uint32_t v) { return float(v >> 8) * 0x1p-24f; }
}  // namespace detail

/// A 32-bit hash of two values (good avalanche; used to key scrambles).
inline uint32_t hash_combine(uint32_t a, uint32_t b) {
    uint32_t h = a ^ (b + 0x9e3779b9u + (a << 6) + (a >> 2));
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

/// The first 2 Sobol dimensions of point `index`, as 32-bit fixed-point fractions.
inline uint32_t sobol_sample(uint32_t index, int dim) {
    if (dim == 0) return detail::reverse_bits(index);
    const auto& t = detail::kSobolDimension1Bytes;
    return t[0][index & 0xffu] ^ t[1][(index >> 8) & 0xffu] ^ t[2][(index >> 16) & 0xffu] ^ t[3][index >> 24];
}

/// Owen scrambling of a 32-bit fraction (a nested uniform scramble keyed by `seed`).
inline uint32_t owen_scramble(uint32_t v, uint32_t seed) {
    return detail::reverse_bits(detail::laine_karras(detail::reverse_bits(v), seed));
}

/// reverse_bits(sobol_sample(reverse_bits(u), 1)), without the two reversals.
inline uint32_t sobol_dimension1_reversed(uint32_t u) {
    const auto& t = detail::kSobolDimension1ReversedBytes;
    return t[0][u & 0xffu] ^ t[1][(u >> 8) & 0xffu] ^ t[2][(u >> 16) & 0xffu] ^ t[3][u >> 24];
}

/// Owen-scrambled Sobol samples with Burley's (2020) hash-based shuffling and padding: each
/// 1D or 2D request uses the first Sobol dimensions of an index shuffled per (pixel, dimension)
/// and an independent nested uniform scramble. The value depends only on (seed, pixel, sample
/// index, dimension), never on threads or tile order. Samples are in [0, 1).
class Sampler {
public:
    explicit Sampler(uint32_t seed) : m_seed(seed) {}

    /// Positions the sampler at sample `index` of pixel (x, y), dimension 0.
    void start(int x, int y, uint32_t index) {
        m_pixel_hash = hash_combine(hash_combine(m_seed, uint32_t(x)), uint32_t(y) * 0x2545f491u + 1u);
        m_index_reversed = detail::reverse_bits(index);
        m_dimension = 0;
    }
    /// Skips to dimension `dim` (for stable dimension layouts across path vertices).
    void set_dimension(uint32_t dim) { m_dimension = dim; }
    uint32_t dimension() const { return m_dimension; }

    // The index shuffled per dimension is owen_scramble(i, key) = reverse(LK(reverse(i), key)),
    // and Sobol dimension 0 is the bit reversal of an index, so its Owen scramble
    // reverse(LK(reverse(reverse(i)))) is reverse(LK(i)). The sampler keeps reverse(i) and
    // the shuffled index's reversal u = LK(reverse(i), key) (dimension 1 reads u's bits
    // through reversed tables): three reversals per 2D sample instead of five, the same values.
    float get_1d() {
        const uint32_t key = hash_combine(m_pixel_hash, m_dimension++);
        return dimension0(key, detail::laine_karras(m_index_reversed, key));
    }
    vec2 get_2d() {
        const vec2 u = get_2d_at(m_dimension);
        m_dimension += 2;
        return u;
    }
    /// The 2D sample get_2d() gives at dimension `dim`, without moving the sampler: the
    /// integrator draws a bounce's fixed dimensions only where the bounce uses them.
    vec2 get_2d_at(uint32_t dim) const {
        const uint32_t key = hash_combine(m_pixel_hash, dim);
        const uint32_t u = detail::laine_karras(m_index_reversed, key);  // reverse(index)
        const float dimension1 = detail::to_unit(detail::reverse_bits(
            detail::laine_karras(sobol_dimension1_reversed(u), hash_combine(key, 0x02e5be93u))));
        return vec2(dimension0(key, u), dimension1);
    }

private:
    /// Sobol dimension 0 of the shuffled index (held reversed as `u`), Owen-scrambled.
    static float dimension0(uint32_t key, uint32_t u) {
        return detail::to_unit(detail::reverse_bits(detail::laine_karras(detail::reverse_bits(u), hash_combine(key, 0x68bc21ebu))));
    }

    uint32_t m_seed;
    uint32_t m_pixel_hash = 0;
    uint32_t m_index_reversed = 0;  // the sample index, bit-reversed
    uint32_t m_dimension = 0;
};

}  // namespace mstamp::render
