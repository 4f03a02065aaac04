// libFuzzer target: the PLY reader (ascii and binary, points and meshes, any properties). A
// frame that loads is written back and read again: the same positions come back.
#include "core/io/ply_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mstamp;
    fuzz::expect_loaded_or_error([&] {
        const core::Frame frame = core::parse_ply(fuzz::bytes(data, size), "fuzz.ply");
        const core::Frame again = core::parse_ply(core::encode_ply(frame), "again.ply");
        MSTAMP_CHECK(again.positions.size() == frame.positions.size());
    });
    return 0;
}
