// libFuzzer target: the OBJ reader (vertices, normals, faces with negative and slashed indices).
#include "core/io/obj_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mstamp;
    fuzz::expect_loaded_or_error(
        [&] { (void)core::parse_obj(fuzz::bytes(data, size), "fuzz.obj"); });
    return 0;
}
