// mstamp.stamps/1 JSON: stable bytes, exact round trip, located errors; clip playback.
#include <gtest/gtest.h>

#include "stamps/clip_playback.h"
#include "stamps/stamps_io.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

stamps::StampSet sample_set() {
    stamps::StampSet set;
    set.fps = 24;
    stamps::StampInstance a;
    a.id = 0;
    a.cluster = 12;
    a.layer = set.intern("fish");
    a.brush = set.intern("fish");
    a.clip = set.intern("swim");
    const stamps::StampParam bend{set.intern("bend"), 0.4}, stretch{set.intern("stretch"), 1.25};
    a.clip_time = 0.25;
    a.position = {0.1f, -2.5f, 3.0f};
    a.orientation = glm::quat(0.5f, 0.5f, -0.5f, 0.5f);
    a.scale = glm::vec3(0.3f);
    a.opacity = 0.75f;
    a.params_count = 2;
    a.tint = {1.0f, 0.5f, 0.25f};
    stamps::StampInstance b = a;
    b.id = 1;
    b.cluster = 13;
    b.clip = 0;
    b.params_begin = 2;  // after a's two params, as the reader places them
    b.params_count = 0;
    b.layer = set.intern("say \"hi\"");
    stamps::StampInstance a3 = a;
    a3.params_begin = 2;
    set.stamps = {a, b, a3};
    set.params = {bend, stretch, bend, stretch};
    set.frames = {{1, 0, 2}, {2, 2, 0}, {3, 2, 1}};
    return set;
}

TEST(StampsIo, WritesTheDesignedFormat) {
    const std::string text = stamps::encode_stamps(sample_set());
    const std::string first =
        "{\"id\": 0, \"cluster\": 12, \"layer\": \"fish\", \"brush\": \"fish\", \"clip\": \"swim\", \"clip_time\": 0.25, "
        "\"position\": [0.1, -2.5, 3], \"orientation\": [0.5, 0.5, -0.5, 0.5], \"scale\": [0.3, 0.3, 0.3], "
        "\"opacity\": 0.75, \"params\": {\"bend\": 0.4, \"stretch\": 1.25}, \"tint\": [1, 0.5, 0.25]}";
    EXPECT_EQ(text.rfind("{\"format\": \"mstamp.stamps/1\", \"fps\": 24,\n \"frames\": [\n  {\"frame\": 1, \"stamps\": [\n   ", 0), 0u)
        << text;
    EXPECT_NE(text.find(first), std::string::npos) << text;
    EXPECT_NE(text.find("\"layer\": \"say \\\"hi\\\"\""), std::string::npos);
    EXPECT_NE(text.find("{\"frame\": 2, \"stamps\": []}"), std::string::npos);
}

TEST(StampsIo, RoundTripsExactlyAndStably) {
    test::ScratchDir dir;
    const stamps::StampSet set = sample_set();
    stamps::write_stamps(dir / "stamps.json", set);
    const stamps::StampSet back = stamps::read_stamps(dir / "stamps.json");
    EXPECT_TRUE(back == set);
    EXPECT_EQ(stamps::encode_stamps(back), stamps::encode_stamps(set));
}

TEST(StampsIo, BadFilesNameTheFileAndPlace) {
    test::expect_error([] { stamps::parse_stamps("{", "s.json"); }, {"s.json: not valid JSON"});
    test::expect_error([] { stamps::parse_stamps("{\"format\": \"mstamp.tracks/1\", \"fps\": 24, \"frames\": []}", "s.json"); },
                       {"s.json: /format: expected \"mstamp.stamps/1\""});
    std::string text = stamps::encode_stamps(sample_set());
    text.replace(text.find("\"scale\": [0.3, 0.3, 0.3]"), 24, "\"scale\": [0.3, 0.3]");
    test::expect_error([&] { stamps::parse_stamps(text, "s.json"); },
                       {"s.json: /frames/0/stamps/0/scale: must be an array of 3 numbers"});
    test::expect_error([] { stamps::read_stamps("/nonexistent/s.json"); }, {"/nonexistent/s.json"});
}

TEST(ClipPlayback, LoopOncePingPong) {
    using stamps::Playback;
    using stamps::PlayMode;
    const double fps = 10.0, d = 2.0;
    // Once: clamps at both ends.
    EXPECT_DOUBLE_EQ(clip_time_at(Playback{PlayMode::Once, 1, 0, 5}, 10, fps, d), 0.5);
    EXPECT_DOUBLE_EQ(clip_time_at(Playback{PlayMode::Once, 1, 0, 5}, 2, fps, d), 0.0);
    EXPECT_DOUBLE_EQ(clip_time_at(Playback{PlayMode::Once, 1, 0, 5}, 100, fps, d), 2.0);
    // Loop: 2.5 s wraps to 0.5; before the start it wraps backwards.
    EXPECT_DOUBLE_EQ(clip_time_at(Playback{PlayMode::Loop, 1, 0, 0}, 25, fps, d), 0.5);
    EXPECT_NEAR(clip_time_at(Playback{PlayMode::Loop, 1, 0, 0}, -5, fps, d), 1.5, 1e-12);
    // Speed and offset: 1 s of scene at double speed plus 0.25 s.
    EXPECT_DOUBLE_EQ(clip_time_at(Playback{PlayMode::Loop, 2, 0.25, 0}, 5, fps, d), 1.25);
    // Ping-pong: forward to 2, then back: 3 s → 1 s, 4 s → 0.
    EXPECT_DOUBLE_EQ(clip_time_at(Playback{PlayMode::PingPong, 1, 0, 0}, 30, fps, d), 1.0);
    EXPECT_DOUBLE_EQ(clip_time_at(Playback{PlayMode::PingPong, 1, 0, 0}, 15, fps, d), 1.5);
    EXPECT_NEAR(clip_time_at(Playback{PlayMode::PingPong, 1, 0, 0}, 40, fps, d), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(clip_time_at(Playback{PlayMode::Loop, 1, 0, 0}, 7, fps, 0.0), 0.0);
}

}  // namespace
}  // namespace mstamp
