// Owen-scrambled Sobol sampler (Burley 2020, "Practical Hash-based Owen Scrambling").
#include "render/sampler.h"

#include <array>

namespace mstamp::render {

namespace {

// Direction numbers of Sobol dimension 1 (primitive polynomial x + 1, m1 = 1, Joe–Kuo):
// m_i = m_{i-1} XOR (m_{i-1} << 1), aligned to the most significant bit.
std::array<uint32_t, 32> make_dimension1() {
    std::array<uint32_t, 32> v{};
    uint32_t m = 1;
    for (int i = 0; i < 32; ++i) {
        if (i > 0) m = m ^ (m << 1);
        v[size_t(i)] = m << (31 - i);
    }
    return v;
}

const std::array<uint32_t, 32> kDimension1 = make_dimension1();

uint32_t reverse_bits(uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
}

// Laine–Karras style permutation with Burley's constants: each bit is flipped by a function of
// the bits below it, which on reversed bits is a nested uniform (Owen) scramble.
uint32_t laine_karras(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

float to_unit(uint32_t v) {
    // 24 significant bits so the result is strictly below 1.
    return float(v >> 8) * 0x1p-24f;
}

}  // namespace

uint32_t hash_combine(uint32_t a, uint32_t b) {
    // A murmur-style finaliser over a mixed pair.
    uint32_t h = a ^ (b + 0x9e3779b9u + (a << 6) + (a >> 2));
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

uint32_t sobol_sample(uint32_t index, int dim) {
    if (dim == 0) return reverse_bits(index);
    uint32_t r = 0;
    for (int i = 0; index; index >>= 1, ++i)
        if (index & 1) r ^= kDimension1[size_t(i)];
    return r;
}

uint32_t owen_scramble(uint32_t v, uint32_t seed) {
    return reverse_bits(laine_karras(reverse_bits(v), seed));
}

void Sampler::start(int x, int y, uint32_t index) {
    m_pixel_hash = hash_combine(hash_combine(m_seed, uint32_t(x)), uint32_t(y) * 0x2545f491u + 1u);
    m_index = index;
    m_dimension = 0;
}

float Sampler::get_1d() {
    const uint32_t key = hash_combine(m_pixel_hash, m_dimension++);
    const uint32_t index = owen_scramble(m_index, key);
    return to_unit(owen_scramble(sobol_sample(index, 0), hash_combine(key, 0x68bc21ebu)));
}

vec2 Sampler::get_2d() {
    const uint32_t key = hash_combine(m_pixel_hash, m_dimension);
    m_dimension += 2;
    const uint32_t index = owen_scramble(m_index, key);
    return vec2(to_unit(owen_scramble(sobol_sample(index, 0), hash_combine(key, 0x68bc21ebu))),
                to_unit(owen_scramble(sobol_sample(index, 1), hash_combine(key, 0x02e5be93u))));
}

}  // namespace mstamp::render
