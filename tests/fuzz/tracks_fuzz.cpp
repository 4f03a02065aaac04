// libFuzzer target: the mstamp.tracks/1 reader. Tracks that load are written and read back:
// the second reading gives the same text again (the writer and reader agree).
#include "core/io/tracks_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mstamp;
    fuzz::expect_loaded_or_error([&] {
        const core::Tracks tracks = core::parse_tracks(fuzz::bytes(data, size), "fuzz.json");
        const std::string text = core::encode_tracks(tracks);
        MSTAMP_CHECK(core::encode_tracks(core::parse_tracks(text, "again.json")) == text);
    });
    return 0;
}
