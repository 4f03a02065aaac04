// Direction numbers of the Owen-scrambled Sobol sampler (Burley 2020, "Practical Hash-based
// Owen Scrambling"); the sampling itself is inline in sampler.h.
#include "render/sampler.h"

namespace mstamp::render::detail {

namespace {

// Sobol dimension 1 (primitive polynomial x + 1, m1 = 1, Joe–Kuo): m_i = m_{i-1} XOR
// (m_{i-1} << 1), aligned to the most significant bit; tabulated per byte of the index.
constexpr std::array<std::array<uint32_t, 256>, 4> make_table() {
    std::array<uint32_t, 32> v{};
    uint32_t m = 1;
    for (int i = 0; i < 32; ++i) {
        if (i > 0) m = m ^ (m << 1);
        v[size_t(i)] = m << (31 - i);
    }
    std::array<std::array<uint32_t, 256>, 4> table{};
    for (int b = 0; b < 4; ++b)
        for (uint32_t x = 0; x < 256; ++x) {
            uint32_t r = 0;
            for (int i = 0; i < 8; ++i)
                if (x & (1u << i)) r ^= v[size_t(8 * b + i)];
            table[size_t(b)][x] = r;
        }
    return table;
}

// The same on reversed bits: entry [k][x] XORs reverse(v_i) for the bits j of x set, where
// bit 8k + j of u is bit i = 31 - (8k + j) of the index reverse(u).
constexpr std::array<std::array<uint32_t, 256>, 4> make_reversed_table() {
    const auto forward = make_table();
    auto reverse = [](uint32_t x) {
        uint32_t r = 0;
        for (int i = 0; i < 32; ++i)
            if (x & (1u << i)) r |= 1u << (31 - i);
        return r;
    };
    std::array<uint32_t, 32> v{};  // v[i]: the index's bit i alone, through the forward table
    for (int i = 0; i < 32; ++i) v[size_t(i)] = forward[size_t(i / 8)][1u << (i % 8)];
    std::array<std::array<uint32_t, 256>, 4> table{};
    for (int b = 0; b < 4; ++b)
        for (uint32_t x = 0; x < 256; ++x) {
            uint32_t r = 0;
            for (int j = 0; j < 8; ++j)
                if (x & (1u << j)) r ^= reverse(v[size_t(31 - (8 * b + j))]);
            table[size_t(b)][x] = r;
        }
    return table;
}

}  // namespace

constexpr std::array<std::array<uint32_t, 256>, 4> kSobolDimension1BytesInit = make_table();
const std::array<std::array<uint32_t, 256>, 4> kSobolDimension1Bytes = kSobolDimension1BytesInit;
constexpr std::array<std::array<uint32_t, 256>, 4> kSobolDimension1ReversedBytesInit = make_reversed_table();
const std::array<std::array<uint32_t, 256>, 4> kSobolDimension1ReversedBytes = kSobolDimension1ReversedBytesInit;

}  // namespace mstamp::render::detail
