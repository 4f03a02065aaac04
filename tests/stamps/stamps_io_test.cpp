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

/// The text of sample_set() with its first `from` replaced by `to` must fail with `fragments`.
void expect_bad(const std::string& from, const std::string& to,
                std::initializer_list<std::string> fragments) {
    std::string text = stamps::encode_stamps(sample_set());
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from << " not in " << text;
    text.replace(at, from.size(), to);
    test::expect_error([&] { stamps::parse_stamps(text, "s.json"); }, fragments);
}

TEST(StampsIo, EveryValueIsCheckedForTypeAndRange) {
    expect_bad("\"opacity\": 0.75", "\"opacity\": -5",
               {"s.json: /frames/0/stamps/0/opacity: must be in [0, 1]"});
    expect_bad("\"opacity\": 0.75", "\"opacity\": 1.5",
               {"s.json: /frames/0/stamps/0/opacity: must be in [0, 1]"});
    expect_bad("\"scale\": [0.3, 0.3, 0.3]", "\"scale\": [0.3, 0, 0.3]",
               {"s.json: /frames/0/stamps/0/scale/1: must be > 0"});
    expect_bad("\"scale\": [0.3, 0.3, 0.3]", "\"scale\": [0.3, 0.3, -2]",
               {"s.json: /frames/0/stamps/0/scale/2: must be > 0"});
    expect_bad("\"position\": [0.1, -2.5, 3]", "\"position\": [0.1, 1e39, 3]",
               {"s.json: /frames/0/stamps/0/position/1: must be finite"});
    expect_bad("\"orientation\": [0.5, 0.5, -0.5, 0.5]", "\"orientation\": [1, 1, 0, 0]",
               {"s.json: /frames/0/stamps/0/orientation: must be a unit quaternion"});
    expect_bad("\"orientation\": [0.5, 0.5, -0.5, 0.5]", "\"orientation\": [0, 0, 0, 0]",
               {"s.json: /frames/0/stamps/0/orientation: must be a unit quaternion"});
    expect_bad("\"tint\": [1, 0.5, 0.25]", "\"tint\": [1, -0.5, 0.25]",
               {"s.json: /frames/0/stamps/0/tint/1: must be >= 0"});
    expect_bad("\"id\": 1", "\"id\": 0",
               {"s.json: /frames/0/stamps/1/id: stamp id 0 appears twice in this frame"});
    expect_bad("\"id\": 0", "\"id\": -1",
               {"s.json: /frames/0/stamps/0/id: must be an integer >= 0"});
    expect_bad("\"cluster\": 12", "\"cluster\": 3000000000",
               {"s.json: /frames/0/stamps/0/cluster: must be an integer >= 0"});
    expect_bad("\"brush\": \"fish\"", "\"brush\": \"\"",
               {"s.json: /frames/0/stamps/0/brush: must not be empty"});
    expect_bad("\"layer\": \"fish\"", "\"layer\": 7",
               {"s.json: /frames/0/stamps/0/layer: must be a string"});
    expect_bad("\"clip_time\": 0.25", "\"clip_time\": null",
               {"s.json: /frames/0/stamps/0/clip_time: must be a number"});
    expect_bad("\"bend\": 0.4", "\"bend\": true",
               {"s.json: /frames/0/stamps/0/params/bend: must be a number"});
    expect_bad("\"tint\": [1, 0.5, 0.25]}", "\"tint\": [1, 0.5, 0.25], \"glow\": 1}",
               {"s.json: /frames/0/stamps/0/glow: unknown key"});
    expect_bad("{\"frame\": 2, \"stamps\": []}", "{\"frame\": 2, \"stamps\": [], \"note\": 1}",
               {"s.json: /frames/1/note: unknown key"});
    expect_bad("\"fps\": 24", "\"fps\": 24, \"version\": 2", {"s.json: /version: unknown key"});
    expect_bad("\"opacity\": 0.75", "\"opacity\": 1e400", {"s.json: not valid JSON", "1e400"});
    expect_bad("{\"frame\": 2,", "{\"frame\": 1,",
               {"s.json: /frames/1/frame: frames must be in increasing order"});
}

TEST(StampsIo, NamesAreCheckedAgainstTheKnownBrushesAndClips) {
    const stamps::StampSet set = sample_set();
    // sample_set's layers are "fish" and "say \"hi\"", both with brush fish; a clip "swim".
    const stamps::KnownBrushes known = {{"fish", {{"fish", {"swim", "turn"}}}},
                                        {"say \"hi\"", {{"fish", {"swim"}}}}};
    EXPECT_NO_THROW(stamps::check_stamp_names(set, known, "s.json"));
    test::expect_error(
        [&] {
            stamps::check_stamp_names(set, {{"fish", {{"fish", {"swim"}}}}}, "s.json");
        },
        {"s.json: /frames/0/stamps/1/layer: no layer 'say \"hi\"' in the scene (its layers: "
         "fish)"});
    test::expect_error(
        [&] {
            stamps::check_stamp_names(set, {{"fish", {{"shark", {"swim"}}}}, {"say \"hi\"", {}}},
                                      "s.json");
        },
        {"s.json: /frames/0/stamps/0/brush: brush 'fish' is not a brush of layer 'fish' (its "
         "brushes: shark)"});
    test::expect_error(
        [&] {
            stamps::check_stamp_names(
                set, {{"fish", {{"fish", {"turn"}}}}, {"say \"hi\"", {{"fish", {}}}}}, "s.json");
        },
        {"s.json: /frames/0/stamps/0/clip: brush 'fish' has no clip 'swim' (its clips: turn)"});
}

TEST(StampsIo, MorphAndBlendExtendTheFormatAndRoundTrip) {
    stamps::StampSet set = sample_set();
    // Stamp 0 of frame 1 blends from "turn" and sets a morph weight; the others do not.
    set.stamps[0].blend_clip = set.intern("turn");
    set.stamps[0].blend_clip_time = 0.5;
    set.stamps[0].blend_weight = 0.25f;
    set.morphs = {{set.intern("#1"), 0.5}, {set.intern("smile"), 1.0}};
    set.stamps[0].morph_count = 2;
    set.stamps[1].morph_begin = set.stamps[2].morph_begin = 2;
    const std::string text = stamps::encode_stamps(set);
    EXPECT_NE(text.find("\"tint\": [1, 0.5, 0.25], \"morph\": {\"#1\": 0.5, \"smile\": 1}, \"blend\": {\"clip\": "
                        "\"turn\", \"clip_time\": 0.5, \"weight\": 0.25}}"),
              std::string::npos)
        << text;
    EXPECT_EQ(stamps::encode_stamps(stamps::parse_stamps(text, "s.json")), text);  // (names interned in read order)
    // Without them the bytes are those of a file written before the extension.
    EXPECT_EQ(stamps::encode_stamps(sample_set()).find("morph"), std::string::npos);
    auto bad = [&](const std::string& from, const std::string& to, std::initializer_list<std::string> want) {
        std::string t = text;
        t.replace(t.find(from), from.size(), to);
        test::expect_error([&] { stamps::parse_stamps(t, "s.json"); }, want);
    };
    bad("\"weight\": 0.25", "\"weight\": 1.5", {"s.json: /frames/0/stamps/0/blend/weight: must be in [0, 1)"});
    bad("\"smile\": 1", "\"smile\": \"big\"", {"s.json: /frames/0/stamps/0/morph/smile: must be a number"});
    bad("\"clip\": \"turn\"", "\"clip\": \"\"", {"s.json: /frames/0/stamps/0/blend/clip: must not be empty"});
    bad("\"weight\": 0.25", "\"weight\": 0.25, \"ease\": 1", {"s.json: /frames/0/stamps/0/blend/ease: unknown key"});
}

TEST(StampsIo, ParamsAndMorphsAreCheckedAgainstTheBrushes) {
    stamps::StampSet set = sample_set();
    const stamps::BrushShapeNames fish{{"stretch", "taper", "twist", "bend", "bend_axis"}, {"smile", ""}};
    stamps::KnownShapes known = {{"fish", {{"fish", fish}}}, {"say \"hi\"", {{"fish", fish}}}};
    EXPECT_NO_THROW(stamps::check_stamp_shapes(set, known, "s.json"));
    known["fish"]["fish"].params = {"coils"};
    test::expect_error([&] { stamps::check_stamp_shapes(set, known, "s.json"); },
                       {"s.json: /frames/0/stamps/0/params/bend: brush 'fish' has no parameter 'bend' (its "
                        "parameters: coils)"});
    known["fish"]["fish"] = fish;
    set.morphs = {{set.intern("#1"), 0.5}, {set.intern("#2"), 1.0}};
    set.stamps[0].morph_count = 2;
    set.stamps[1].morph_begin = set.stamps[2].morph_begin = 2;
    test::expect_error([&] { stamps::check_stamp_shapes(set, known, "s.json"); },
                       {"s.json: /frames/0/stamps/0/morph/#2: brush 'fish' has no morph target '#2'"});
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
