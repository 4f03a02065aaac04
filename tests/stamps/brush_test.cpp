// Brushes: the shipped glTF brushes, procedural springs and leaves, pose keys, bad input.
#include "stamps/brush.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "stamps/gltf_brush.h"
#include "stamps/leaf_brush.h"
#include "stamps/spring_brush.h"
#include "tests/test_util.h"

namespace mstamp::stamps {
namespace {

const std::string kBrushes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/";
constexpr float kTol = 1e-5f;

void expect_near(const glm::vec3& got, const glm::vec3& want, const std::string& what,
                 float tol = kTol) {
    EXPECT_NEAR(got.x, want.x, tol) << what;
    EXPECT_NEAR(got.y, want.y, tol) << what;
    EXPECT_NEAR(got.z, want.z, tol) << what;
}

glm::vec3 rotate_y(const glm::vec3& v, float a) {
    return {v.x * std::cos(a) + v.z * std::sin(a), v.y, -v.x * std::sin(a) + v.z * std::cos(a)};
}

size_t max_z_vertex(const core::Mesh& m) {
    size_t best = 0;
    for (size_t i = 1; i < m.positions.size(); ++i)
        if (m.positions[i].z > m.positions[best].z) best = i;
    return best;
}

TEST(ShippedBrushes, ClipsRadiusAndAxes) {
    struct Expect {
        const char* file;
        std::vector<std::pair<std::string, double>> clips;
    };
    const std::vector<Expect> all = {
        {"fish.glb", {{"swim", 1.0}, {"turn", 1.5}}},
        {"butterfly.glb", {{"spawn", 1.0}, {"idle", 2.0}, {"takeoff", 1.0}}},
        {"bird.glb", {{"flap", 0.5}, {"glide", 2.0}}}};
    for (const Expect& e : all) {
        const GltfBrush brush(kBrushes + e.file);
        const std::vector<ClipInfo> clips = brush.clips();
        ASSERT_EQ(clips.size(), e.clips.size()) << e.file;
        for (size_t i = 0; i < clips.size(); ++i) {
            EXPECT_EQ(clips[i].name, e.clips[i].first) << e.file;
            EXPECT_NEAR(clips[i].duration_seconds, e.clips[i].second, 1e-6) << e.file;
        }
        EXPECT_NEAR(brush.frame().radius, 1.0f, 1e-4f) << e.file;
        expect_near(brush.frame().forward, {0, 0, 1}, e.file);
        expect_near(brush.frame().up, {0, 1, 0}, e.file);
        ASSERT_FALSE(brush.asset().materials.empty()) << e.file;
        const core::GltfMaterial& m = brush.asset().materials[0];
        ASSERT_TRUE(m.base_color_texture.is_present()) << e.file;
        const core::GltfImage& im = brush.asset().images[size_t(m.base_color_texture.image)];
        EXPECT_EQ(im.rgba.size(), size_t(im.width * im.height * 4)) << e.file;
        EXPECT_GT(im.width, 0) << e.file;
    }
    const GltfBrush fish(kBrushes + "fish.glb");
    test::expect_error([&] { fish.clip_index("swimm"); },
                       {"fish.glb: animation 'swimm' not found; clips: swim, turn"});
}

// The nose lies ahead of the first spine joint, so only that joint moves it: at t = 0.25 s (a
// keyframe) it is turned by 0.04·sin(π/2) = 0.04 rad about Y around the joint at (0,0,z0).
TEST(ShippedBrushes, FishSwimMovesTheNoseByTheFirstJoint) {
    const GltfBrush fish(kBrushes + "fish.glb");
    const float z0 = fish.asset().nodes[1].translation.z;
    const core::Mesh rest = fish.poser().rest();
    const size_t nose = max_z_vertex(rest);
    const core::Mesh m = fish.pose(fish.key(fish.clip_index("swim"), 0.25));
    const glm::vec3 pivot(0, 0, z0);
    expect_near(m.positions[nose], pivot + rotate_y(rest.positions[nose] - pivot, 0.04f), "nose");
    // The clip loops: its poses at t = 0 and t = 1 s agree, and both times give the same key.
    const core::Mesh a = fish.poser().pose(0, 0.0), b = fish.poser().pose(0, 1.0);
    for (size_t i = 0; i < a.positions.size(); ++i)
        expect_near(a.positions[i], b.positions[i], "loop");
    EXPECT_EQ(fish.key(0, 1.0), fish.key(0, 0.0));
}

// spawn at t = 0: the root is scaled by 0.3 and the right wing is turned 80° about Z at its
// hinge (0.05·k, 0, 0), k the normalisation the asset stores in the hinge translation.
TEST(ShippedBrushes, ButterflySpawnStartsFoldedAndSmall) {
    const GltfBrush b(kBrushes + "butterfly.glb");
    const core::GltfAsset& a = b.asset();
    const glm::vec3 hinge = a.nodes[3].translation;
    const glm::vec3 v = a.meshes[2].primitives[0].positions[5];  // a right-wing vertex
    const float t = 80.0f * float(M_PI) / 180.0f;
    const glm::vec3 rotated(v.x * std::cos(t) - v.y * std::sin(t),
                            v.x * std::sin(t) + v.y * std::cos(t), v.z);
    const core::Mesh m = b.pose(b.key(b.clip_index("spawn"), 0.0, {core::PlayMode::Once}));
    // Right-wing vertices follow body (99) and left wing (26) in the draw order.
    expect_near(m.positions[99 + 26 + 5], 0.3f * (hinge + rotated), "folded wing");
    // takeoff leaves: the root rises 2.5·k over the clip (k = hinge.x / 0.05).
    const float k = hinge.x / 0.05f;
    const core::Mesh end = b.pose(b.key(b.clip_index("takeoff"), 1.0, {core::PlayMode::Once}));
    const core::Mesh start = b.pose(b.key(b.clip_index("takeoff"), 0.0, {core::PlayMode::Once}));
    expect_near(end.positions[0] - start.positions[0], {0, 2.5f * k, 1.2f * k}, "takeoff body",
                1e-4f);
}

TEST(ShippedBrushes, TruncatedCopiesFailCleanly) {
    for (const char* file : {"fish.glb", "butterfly.glb", "bird.glb"}) {
        const std::string bytes = core::read_file(kBrushes + file);
        int cases = 0;
        for (size_t len = 0; len < bytes.size(); len += bytes.size() / 61 + 1, ++cases)
            EXPECT_THROW(core::parse_gltf(bytes.substr(0, len), file), mstamp::Error)
                << file << " " << len;
        EXPECT_GT(cases, 60);
        // A flipped byte in the JSON chunk either parses or fails cleanly, never crashes.
        for (size_t pos = 20; pos < 400 && pos < bytes.size(); pos += 7) {
            std::string bad = bytes;
            bad[pos] = char(bad[pos] ^ 0x5a);
            try {
                core::parse_gltf(bad, file);
            } catch (const mstamp::Error&) {
            }
        }
    }
}

TEST(Spring, GeometryFollowsItsParameters) {
    const SpringBrush spring;
    ASSERT_EQ(spring.params().size(), 6u);
    // Rest (5 coils, stretch 1, no bend): the wire stays within 0.3 ± 0.045 of the Y axis and
    // spans y ∈ [−0.8, 0.8] up to the wire radius.
    const core::Mesh rest = spring.pose(spring.key(-1, 0.0));
    for (size_t i = 0; i + 2 < rest.positions.size(); ++i) {  // the last two are cap centres
        const glm::vec3 p = rest.positions[i];
        const float r = std::sqrt(p.x * p.x + p.z * p.z);
        EXPECT_LE(r, 0.3f + 0.045f + 1e-4f);
        EXPECT_GE(r, 0.3f - 0.045f - 1e-4f);
        EXPECT_LE(std::abs(p.y), 0.8f + 0.045f + 1e-4f);
    }
    // Stretch 2 doubles the height: the top cap centre is at y = −0.8 + 3.2 = 2.4.
    const core::Mesh tall = SpringBrush::build(5, 2, 0, 0);
    EXPECT_NEAR(tall.positions.back().y, 2.4f, 1e-4f);
    // Bend π/2: the axis end is at (H/β)(1 − cos β, sin β) − (0, 0.8) = (1.6/(π/2), 1.6/(π/2) −
    // 0.8); the top cap centre lies on the coil, 0.3 from it.
    const float a = 1.6f / float(M_PI / 2);
    const core::Mesh bent = SpringBrush::build(5, 1, M_PI / 2, 0);
    EXPECT_NEAR(glm::length(bent.positions.back() - glm::vec3(a, a - 0.8f, 0)), 0.3f, 1e-3f);
    // Coils are quantised to quarter turns: 5.1 and 5.0 are the same pose; 5.25 is not.
    EXPECT_EQ(spring.key(-1, 0, {}, {5.1}), spring.key(-1, 0, {}, {5.0}));
    EXPECT_NE(spring.key(-1, 0, {}, {5.25}), spring.key(-1, 0, {}, {5.0}));
    test::expect_error(
        [&] {
            spring.param_values({{"coil", 3}});
        },
        {"spring: unknown parameter 'coil'; parameters: coils, stretch, bend, twist, taper, bend_axis"});
    test::expect_error([&] { spring.clip_index("bounce"); },
                       {"spring: animation 'bounce' not found; clips: (none)"});
}

TEST(Leaf, CurlRollsTheBladeOntoAnArc) {
    const LeafBrush leaf(LeafBrush::Shape::Leaf);
    const core::Mesh flat = leaf.pose(leaf.key(-1, 0));
    for (const glm::vec3& p : flat.positions) EXPECT_EQ(p.y, 0.0f);
    for (const glm::vec3& n : flat.normals) expect_near(n, {0, 1, 0}, "flat normal");
    // Face normals agree with the vertex normals (+Y) on the flat blade (a mid-blade triangle:
    // the rows at base and tip have zero width).
    const glm::uvec3 t = flat.triangles[flat.triangles.size() / 2];
    const glm::vec3 fn = glm::cross(flat.positions[t.y] - flat.positions[t.x],
                                    flat.positions[t.z] - flat.positions[t.x]);
    EXPECT_GT(fn.y, 0.0f);
    // Curl π over length 2: curvature π/2, the tip's midline point at (0, (1 − cos π)/k, sin π/k −
    // 1).
    const core::Mesh rolled = LeafBrush::build(LeafBrush::Shape::Leaf, M_PI);
    const size_t tip_mid = 24 * 9 + 4;  // last row, middle column
    expect_near(rolled.positions[tip_mid], {0, float(4 / M_PI), -1}, "tip");
    // A petal is wider than a leaf toward its tip (row 18 of 24).
    const core::Mesh petal = LeafBrush::build(LeafBrush::Shape::Petal, 0);
    EXPECT_GT(petal.positions[18 * 9].x * -1, flat.positions[18 * 9].x * -1);
}

TEST(Brush, KeysQuantiseTimeAndFollowPlayModes) {
    GltfBrush fish(kBrushes + "fish.glb");
    EXPECT_EQ(fish.pose_rate(), 48.0);
    EXPECT_EQ(fish.key(0, 0.26).time_step, 12);  // 0.26·48 = 12.48
    EXPECT_EQ(fish.key(0, 1.26).time_step, 12);  // loops after 1 s
    EXPECT_EQ(fish.key(0, 1.26, {core::PlayMode::Once}).time_step, 48);
    EXPECT_EQ(fish.key(0, 1.25, {core::PlayMode::PingPong}).time_step,
              36);  // 0.75 s on the way back
    EXPECT_EQ(fish.key(0, 9.0, {core::PlayMode::Hold, 0.5}).time_step, 24);
    fish.set_pose_rate(10);
    EXPECT_EQ(fish.key(0, 0.26).time_step, 3);
    test::expect_error([&] { fish.set_pose_rate(0); }, {"fish.glb: pose rate must be > 0"});
    test::expect_error([&] { open_brush("cube"); }, {"cube: not a brush"});
    test::expect_error([&] { open_brush(kBrushes + "missing.glb"); },
                       {"missing.glb: no such file"});
}

}  // namespace
}  // namespace mstamp::stamps
