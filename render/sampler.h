// Deterministic low-discrepancy samples per (seed, pixel, sample index, dimension).
#pragma once

#include <cstdint>

#include "render/math.h"

namespace mstamp::render {

/// Owen-scrambled Sobol samples with Burley's (2020) hash-based shuffling and padding: each
/// 1D or 2D request uses the first Sobol dimensions of an index shuffled per (pixel, dimension)
/// and an independent nested uniform scramble. The value depends only on (seed, pixel, sample
/// index, dimension), never on threads or tile order. Samples are in [0, 1).
class Sampler {
public:
    explicit Sampler(uint32_t seed) : m_seed(seed) {}

    /// Positions the sampler at sample `index` of pixel (x, y), dimension 0.
    void start(int x, int y, uint32_t index);
    /// Skips to dimension `dim` (for stable dimension layouts across path vertices).
    void set_dimension(uint32_t dim) { m_dimension = dim; }
    uint32_t dimension() const { return m_dimension; }

    float get_1d();
    vec2 get_2d();

private:
    uint32_t m_seed;
    uint32_t m_pixel_hash = 0;
    uint32_t m_index = 0;
    uint32_t m_dimension = 0;
};

/// The first 2 Sobol dimensions of point `index`, as 32-bit fixed-point fractions.
uint32_t sobol_sample(uint32_t index, int dim);
/// Owen scrambling of a 32-bit fraction (a nested uniform scramble keyed by `seed`).
uint32_t owen_scramble(uint32_t v, uint32_t seed);
/// A 32-bit hash of two values (good avalanche; used to key scrambles).
uint32_t hash_combine(uint32_t a, uint32_t b);

}  // namespace mstamp::render
