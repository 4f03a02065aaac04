// Clip blending, shader-set clip time and morph weights: in the shader runtime and in poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/io/gltf_asset.h"
#include "stamps/gltf_brush.h"
#include "stamps/stamp_engine.h"
#include "tests/core/gltf_test_assets.h"
#include "tests/stamps/stamps_test_util.h"

namespace mstamp::stamps {
namespace {

const std::string kBrushes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/";

bool same_positions(const core::Mesh& a, const core::Mesh& b) {
    return a.positions.size() == b.positions.size() &&
           std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(glm::vec3)) == 0;
}

float max_distance(const core::Mesh& a, const core::Mesh& b) {
    float d = 0.0f;
    for (size_t i = 0; i < a.positions.size(); ++i) d = std::max(d, glm::length(a.positions[i] - b.positions[i]));
    return d;
}

// One fish cluster alive over frames 0..20; `body` is shade()'s body.
StampSet run_fish(const std::string& body) {
    InMemoryBrushCatalog brushes;
    brushes.add({"fish", 1.0, {0, 0, 1}, {0, 1, 0}, {{"swim", 1.0}, {"turn", 1.5}}});
    core::Tracks tracks = test::make_tracks(0, 20);
    tracks.clusters.push_back(test::make_track(0, 0, 20, 0.5f, [](int f) { return glm::vec3(float(f), 0, 0); },
                                               [](int) { return glm::vec3(24, 0, 0); }));
    const ShaderLayer layer{"fish", {"blend.lua", "function shade(c, stamp)\n  stamp.brush = 'fish'\n" + body + "end\n"},
                            &tracks, &brushes, {}};
    return evaluate_stamps({layer});
}

const StampInstance& at_frame(const StampSet& set, int frame) {
    for (const StampFrame& f : set.frames)
        if (f.frame == frame) return set.stamps_of(f)[0];
    throw std::runtime_error("no frame " + std::to_string(frame));
}

TEST(ClipBlend, PlayWithBlendCrossFadesFromThePreviousFramesClip) {
    // Swim until frame 5, then turn, blending over 0.25 s (6 frames at 24 fps).
    const StampSet set = run_fish(
        "  if c.frame < 5 then stamp:play('swim', {loop = true}) else stamp:play('turn', {start = 5, blend = 0.25}) end\n");
    const StampInstance& before = at_frame(set, 4);
    EXPECT_EQ(set.name(before.clip), "swim");
    EXPECT_EQ(before.blend_clip, 0u);
    // The frame of the change: all of the previous frame's pose, held.
    const StampInstance& start = at_frame(set, 5);
    EXPECT_EQ(set.name(start.clip), "turn");
    EXPECT_EQ(set.name(start.blend_clip), "swim");
    EXPECT_DOUBLE_EQ(start.blend_clip_time, before.clip_time);
    EXPECT_EQ(start.blend_weight, 0.0f);
    const StampInstance& mid = at_frame(set, 8);
    EXPECT_EQ(set.name(mid.blend_clip), "swim");
    EXPECT_DOUBLE_EQ(mid.blend_clip_time, before.clip_time);
    EXPECT_FLOAT_EQ(mid.blend_weight, 0.5f);
    // Six frames on, the new clip alone.
    EXPECT_EQ(at_frame(set, 11).blend_clip, 0u);
    EXPECT_EQ(set.name(at_frame(set, 11).clip), "turn");
    // Without blend: a cut.
    const StampSet cut = run_fish("  stamp:play(c.frame < 5 and 'swim' or 'turn')\n");
    EXPECT_EQ(at_frame(cut, 5).blend_clip, 0u);
}

TEST(ClipBlend, ClipTimeAndMorphAreSettable) {
    const StampSet set = run_fish(
        "  stamp:play('swim')\n  stamp.clip_time = 1 - c.frame / 40\n  stamp.params = {bend = 0.25}\n");
    EXPECT_DOUBLE_EQ(at_frame(set, 10).clip_time, 0.75);
    ASSERT_EQ(at_frame(set, 10).params_count, 1u);
}

TEST(ClipBlend, BlendEndsAreTheTwoClipsPoses) {
    const GltfBrush fish(kBrushes + "fish.glb");
    const int swim = fish.clip_index("swim"), turn = fish.clip_index("turn");
    PoseRequest r;
    r.clip = turn;
    r.time_seconds = 0.25;  // on the pose grid (48 per second)
    r.blend_clip = swim;
    r.blend_time_seconds = 0.5;
    r.playback = {core::PlayMode::Once};
    // Blend start: the previous clip's pose, bit for bit.
    r.blend_weight = 0.0;
    const core::Mesh start = fish.pose(fish.key(r));
    EXPECT_TRUE(same_positions(start, fish.poser().pose(swim, 0.5)));
    // Blend end: the new clip's.
    r.blend_weight = 1.0;
    const core::Mesh end = fish.pose(fish.key(r));
    EXPECT_TRUE(same_positions(end, fish.poser().pose(turn, 0.25)));
    // In between: near each end close to it, and the two clips differ.
    ASSERT_GT(max_distance(start, end), 0.05f);
    r.blend_weight = 1.0 / 32;
    EXPECT_LT(max_distance(fish.pose(fish.key(r)), start), 0.25f * max_distance(start, end));
    r.blend_weight = 31.0 / 32;
    EXPECT_LT(max_distance(fish.pose(fish.key(r)), end), 0.25f * max_distance(start, end));
    r.blend_weight = 0.5;
    const core::Mesh half = fish.pose(fish.key(r));
    EXPECT_GT(max_distance(half, start), 0.1f * max_distance(start, end));
    EXPECT_GT(max_distance(half, end), 0.1f * max_distance(start, end));
}

// The unit cube with morph targets "up" and "wide", default weights (0.5, 0)
// (tests/core/gltf_test_assets.h).
std::shared_ptr<const core::GltfAsset> morph_cube() {
    return std::make_shared<const core::GltfAsset>(core::parse_gltf(test::morph_cube(), "cube.gltf"));
}

TEST(MorphWeights, ByNameOrIndexOverrideTheDefaults) {
    const GltfBrush cube(morph_cube(), "cube.gltf");
    EXPECT_EQ(cube.morph_targets(), (std::vector<std::string>{"up", "wide"}));
    EXPECT_EQ(cube.morph_index("wide"), 1);
    EXPECT_EQ(cube.morph_index("#0"), 0);
    EXPECT_THROW(cube.morph_index("tall"), Error);
    EXPECT_THROW(cube.morph_index("#2"), Error);
    auto top_and_side = [&](std::vector<std::pair<int, double>> morphs) {
        PoseRequest r;
        r.morphs = std::move(morphs);
        const core::Mesh m = cube.pose(cube.key(r));
        float top = 0.0f, side = 0.0f;
        for (const glm::vec3& v : m.positions) top = std::max(top, v.y), side = std::max(side, v.x);
        return std::pair{top, side};
    };
    EXPECT_EQ(top_and_side({}), (std::pair{1.5f, 1.0f}));           // the defaults: up 0.5
    EXPECT_EQ(top_and_side({{0, 1.0}}), (std::pair{2.0f, 1.0f}));   // up 1
    EXPECT_EQ(top_and_side({{1, 1.0}}), (std::pair{1.5f, 1.5f}));   // wide 1, up stays 0.5
    EXPECT_EQ(top_and_side({{1, 1.0}, {0, 0.0}}), (std::pair{1.0f, 1.5f}));
}

}  // namespace
}  // namespace mstamp::stamps
