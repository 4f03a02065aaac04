// libFuzzer target: the mstamp.stamps/1 reader. Stamps that load are written and read back to
// the same stamp set (the writer emits only what the reader accepts).
#include "stamps/stamps_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mstamp;
    fuzz::expect_loaded_or_error([&] {
        const stamps::StampSet set = stamps::parse_stamps(fuzz::bytes(data, size), "fuzz.json");
        const std::string text = stamps::encode_stamps(set);
        MSTAMP_CHECK(stamps::encode_stamps(stamps::parse_stamps(text, "again.json")) == text);
        stamps::check_stamp_names(set, {{"fish", {{"fish", {"swim"}}}}}, "fuzz.json");
    });
    return 0;
}
