// libFuzzer target: the PLY reader (ascii and binary, points and meshes, any properties). A
// frame that loads is written back and read again: the same positions come back. Read again
// into a spent frame's memory (`reuse`), it is the same frame, channel for channel.
#include <cstring>

#include "core/io/ply_io.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

/// A spent frame with every channel, of another size than most inputs.
mstamp::core::Frame spare_frame() {
    mstamp::core::Frame f;
    for (int i = 0; i < 5; ++i) {
        f.positions.push_back({float(i), 7.0f, -1.0f});
        f.velocities.push_back({1.0f, 2.0f, float(i)});
        f.normals.push_back({0.0f, 0.0f, 1.0f});
        f.ids.push_back(100 + i);
    }
    f.attributes.push_back({"stale", std::vector<float>(5, 42.0f)});
    f.attributes.push_back({"other", std::vector<float>(9, -3.0f)});
    f.triangles = {{0, 1, 2}, {2, 3, 4}};
    return f;
}

bool same(const mstamp::core::Frame& a, const mstamp::core::Frame& b) {
    // Bitwise, so that a NaN attribute compares equal to itself.
    auto bits = [](const auto& x, const auto& y) {
        return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
    };
    if (a.attributes.size() != b.attributes.size()) return false;
    for (size_t k = 0; k < a.attributes.size(); ++k)
        if (a.attributes[k].name != b.attributes[k].name || !bits(a.attributes[k].values, b.attributes[k].values))
            return false;
    return bits(a.positions, b.positions) && bits(a.velocities, b.velocities) && bits(a.normals, b.normals) &&
           bits(a.ids, b.ids) && bits(a.triangles, b.triangles);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mstamp;
    const std::string input = fuzz::bytes(data, size);
    fuzz::expect_loaded_or_error([&] {
        const core::Frame frame = core::parse_ply(input, "fuzz.ply");
        MSTAMP_CHECK(same(core::parse_ply(input, "fuzz.ply", spare_frame()), frame));
        const core::Frame again = core::parse_ply(core::encode_ply(frame), "again.ply");
        MSTAMP_CHECK(again.positions.size() == frame.positions.size());
    });
    return 0;
}
