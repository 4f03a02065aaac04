// glTF 2.0: loading, skinning, morph targets, the three samplers, play modes, glTF input
// sequences, and bad input. Expected positions are worked out by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/io/gltf_asset.h"
#include "core/io/gltf_pose.h"
#include "core/io/sequence.h"
#include "tests/core/gltf_test_assets.h"
#include "tests/test_util.h"

namespace mstamp::core {
namespace {

using test::GltfJson;
using test::morph_cube;

constexpr float kTol = 1e-5f;
const float kS45 = std::sqrt(0.5f);

void expect_near(const glm::vec3& got, const glm::vec3& want, const std::string& what) {
    EXPECT_NEAR(got.x, want.x, kTol) << what;
    EXPECT_NEAR(got.y, want.y, kTol) << what;
    EXPECT_NEAR(got.z, want.z, kTol) << what;
}

std::shared_ptr<const GltfAsset> parse(const std::string& json,
                                       const std::string& name = "test.gltf") {
    return std::make_shared<const GltfAsset>(parse_gltf(json, name));
}

// Two joints: root at the origin, child at (0,1,0) rotated about Z from 0° to 90° over 1 s.
// Vertices at y = 0 follow the root, y = 1 half/half (stored 0.25/0.25: normalised on load),
// y = 2 the child. The skinned node's own translation (10,0,0) must be ignored.
std::string two_bone_skin() {
    GltfJson g;
    const int pos =
        g.floats({-0.5f, 0, 0, 0.5f, 0, 0, -0.5f, 1, 0, 0.5f, 1, 0, -0.5f, 2, 0, 0.5f, 2, 0},
                 "VEC3", 3, true);
    const int idx = g.ushorts({0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4}, "SCALAR", 1);
    const int joints = g.ushorts(
        {0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0}, "VEC4", 4);
    const int weights = g.floats(
        {1, 0, 0, 0, 1, 0, 0, 0, 0.25f, 0.25f, 0, 0, 0.25f, 0.25f, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0},
        "VEC4", 4);
    const int ibm = g.floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1,  //
                              1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1},
                             "MAT4", 16);
    const int times = g.floats({0, 1}, "SCALAR", 1, true);
    const int rot = g.floats({0, 0, 0, 1, 0, 0, kS45, kS45}, "VEC4", 4);
    return g.document(
        "\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],"
        "\"nodes\":[{\"mesh\":0,\"skin\":0,\"translation\":[10,0,0]},{\"children\":[2]},{"
        "\"translation\":[0,1,0]}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
        std::to_string(pos) + ",\"JOINTS_0\":" + std::to_string(joints) +
        ",\"WEIGHTS_0\":" + std::to_string(weights) + "},\"indices\":" + std::to_string(idx) +
        "}]}],"
        "\"skins\":[{\"joints\":[1,2],\"inverseBindMatrices\":" +
        std::to_string(ibm) +
        "}],"
        "\"animations\":[{\"name\":\"bend\",\"samplers\":[{\"input\":" +
        std::to_string(times) + ",\"output\":" + std::to_string(rot) +
        "}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":2,\"path\":\"rotation\"}}]}]");
}

// A triangle (1,0,0), (0,1,0), (0,0,1) on node 1, child of a matrix node translating by (0,5,0).
// Node 1 has translation CUBICSPLINE over [0, 2] (key 0: value 0, out-tangent (1,0,0); key 1:
// in-tangent (3,0,0), value (2,0,0)), rotation LINEAR about Y over [0,1,2]: 0°, 90°, and 135°
// stored with a negated quaternion (slerp must take the short way), scale STEP 1 → 2 at t = 1.
std::string sampler_node() {
    GltfJson g;
    const int pos = g.floats({1, 0, 0, 0, 1, 0, 0, 0, 1}, "VEC3", 3, true);
    const int t2 = g.floats({0, 2}, "SCALAR", 1, true);
    const int t3 = g.floats({0, 1, 2}, "SCALAR", 1, true);
    const int t1 = g.floats({0, 1}, "SCALAR", 1, true);
    const int tr = g.floats({9, 9, 9, 0, 0, 0, 1, 0, 0, 3, 0, 0, 2, 0, 0, 9, 9, 9}, "VEC3", 3);
    const float s675 = std::sin(67.5f * float(M_PI) / 180.0f),
                c675 = std::cos(67.5f * float(M_PI) / 180.0f);
    const int rot = g.floats({0, 0, 0, 1, 0, kS45, 0, kS45, 0, -s675, 0, -c675}, "VEC4", 4);
    const int sc = g.floats({1, 1, 1, 2, 2, 2}, "VEC3", 3);
    return g.document(
        "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
        "\"nodes\":[{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,5,0,1],\"children\":[1]},{\"mesh\":0,"
        "\"name\":\"tri\"}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
        std::to_string(pos) +
        "}}]}],"
        "\"animations\":[{\"name\":\"all\",\"samplers\":["
        "{\"input\":" +
        std::to_string(t2) + ",\"output\":" + std::to_string(tr) +
        ",\"interpolation\":\"CUBICSPLINE\"},"
        "{\"input\":" +
        std::to_string(t3) + ",\"output\":" + std::to_string(rot) +
        ",\"interpolation\":\"LINEAR\"},"
        "{\"input\":" +
        std::to_string(t1) + ",\"output\":" + std::to_string(sc) +
        ",\"interpolation\":\"STEP\"}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
        "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"rotation\"}},"
        "{\"sampler\":2,\"target\":{\"node\":1,\"path\":\"scale\"}}]}]");
}

TEST(Gltf, TwoBoneSkinFollowsTheJoints) {
    const GltfPoser poser(parse(two_bone_skin()));
    // Rest: the bind pose, untouched by the skinned node's translation.
    const Mesh rest = poser.rest();
    ASSERT_EQ(rest.positions.size(), 6u);
    expect_near(rest.positions[5], {0.5f, 2, 0}, "rest vertex 5");
    // t = 0.5: the child is rotated 45° about Z (c = s = √½). Vertex 5 (0.5,2) follows the child:
    // T(0,1)·R45·T(0,-1)·(0.5,2) = R45·(0.5,1) + (0,1) = (0.5c − s, 0.5s + c + 1).
    const Mesh m = poser.pose(0, 0.5);
    const float c = kS45, s = kS45;
    expect_near(m.positions[5], {0.5f * c - s, 0.5f * s + c + 1, 0}, "vertex 5");
    // Vertex 4 (-0.5,2): R45·(-0.5,1) + (0,1) = (−0.5c − s, −0.5s + c + 1).
    expect_near(m.positions[4], {-0.5f * c - s, -0.5f * s + c + 1, 0}, "vertex 4");
    // Vertex 3 (0.5,1), half/half: ((0.5,1) + (R45·(0.5,0) + (0,1))) / 2 = ((0.5 + 0.5c)/2, (2 +
    // 0.5s)/2).
    expect_near(m.positions[3], {(0.5f + 0.5f * c) / 2, (2 + 0.5f * s) / 2, 0}, "vertex 3");
    expect_near(m.positions[0], {-0.5f, 0, 0}, "vertex 0");
    // t = 1: 90°, vertex 5 → R90·(0.5,1) + (0,1) = (−1, 1.5).
    expect_near(poser.pose(0, 1.0).positions[5], {-1, 1.5f, 0}, "vertex 5 at t=1");
    // Normals are computed from the posed triangles: the mesh lies in z = 0.
    EXPECT_NEAR(std::abs(m.normals[0].z), 1.0f, kTol);
}

// Joints need not be in the scene: they are evaluated all the same, only meshes are scene-bound.
TEST(Gltf, JointsOutsideTheSceneStillDriveTheSkin) {
    std::string doc = two_bone_skin();
    const std::string roots = "\"scenes\":[{\"nodes\":[0,1]}]";
    ASSERT_NE(doc.find(roots), std::string::npos);
    doc.replace(doc.find(roots), roots.size(), "\"scenes\":[{\"nodes\":[0]}]");
    const GltfPoser poser(parse(doc));
    expect_near(poser.pose(0, 1.0).positions[5], {-1, 1.5f, 0}, "vertex 5 at t=1");
}

TEST(Gltf, MorphTargetCubeBlendsDefaultAndAnimatedWeights) {
    const auto asset = parse(morph_cube());
    ASSERT_EQ(asset->meshes.size(), 1u);
    EXPECT_EQ(asset->meshes[0].target_count(), 2u);
    ASSERT_EQ(asset->meshes[0].target_names.size(), 2u);
    EXPECT_EQ(asset->meshes[0].target_names[1], "wide");
    const GltfPoser poser(asset);
    // Vertex 7 is (1,1,1). Rest: default weights (0.5, 0) → (1, 1 + 0.5, 1).
    expect_near(poser.rest().positions[7], {1, 1.5f, 1}, "rest");
    // t = 0.5 of "grow": weights (0.25, 0.25) → (1 + 0.125, 1 + 0.25, 1).
    expect_near(poser.pose(0, 0.5).positions[7], {1.125f, 1.25f, 1}, "t=0.5");
    expect_near(poser.pose(0, 2.0).positions[7], {1.5f, 2, 1}, "t=2");
    expect_near(poser.pose(0, 0.5).positions[0], {0, 0, 0}, "vertex 0");
    // Node weights override the mesh defaults: (0, 1) → (1.5, 1, 1) at rest.
    const GltfPoser node(parse(morph_cube(",\"weights\":[0,1]")));
    expect_near(node.rest().positions[7], {1.5f, 1, 1}, "node weights");
}

TEST(Gltf, CubicLinearAndStepSamplersOnOneNode) {
    const GltfPoser poser(parse(sampler_node()));
    // t = 0.5: cubic u = 0.25 → x = h10·2·1 + h01·2 + h11·2·3 with h10 = 0.140625, h01 = 0.15625,
    // h11 = −0.046875 → 0.3125. Rotation 45° about Y: (1,0,0) → (c, 0, −s). Scale 1.
    expect_near(poser.pose(0, 0.5).positions[0], {0.3125f + kS45, 5, -kS45}, "t=0.5");
    // t = 0.99: scale still 1 (STEP): vertex (0,1,0) is only moved by the parent, y = 1 + 5.
    EXPECT_NEAR(poser.pose(0, 0.99).positions[1].y, 6.0f, kTol);
    // t = 1: u = 0.5 → x = 0.125·2·1 + 0.5·2 − 0.125·2·3 = 0.5; 90° about Y; scale 2:
    // (1,0,0) → (2,0,0) → (0,0,−2) → (0.5, 5, −2).
    expect_near(poser.pose(0, 1.0).positions[0], {0.5f, 5, -2}, "t=1");
    // t = 1.5: u = 0.75 → x = 0.046875·2 + 0.84375·2 − 0.140625·6 = 0.9375; rotation halfway
    // between 90° and 135° the short way: 112.5°; (2,0,0) → (2cos112.5°, 0, −2sin112.5°).
    const float a = 112.5f * float(M_PI) / 180.0f;
    const Mesh m = poser.pose(0, 1.5);
    expect_near(m.positions[0], {0.9375f + 2 * std::cos(a), 5, -2 * std::sin(a)}, "t=1.5 vertex 0");
    expect_near(m.positions[1], {0.9375f, 7, 0}, "t=1.5 vertex 1");
    // After the last key everything holds its last value: (2,0,0), 135°, 2.
    const float b = 135.0f * float(M_PI) / 180.0f;
    expect_near(poser.pose(0, 3.0).positions[0], {2 + 2 * std::cos(b), 5, -2 * std::sin(b)}, "t=3");
}

TEST(Gltf, SamplerTablesDirectly) {
    GltfSampler s;
    s.interpolation = GltfInterpolation::CubicSpline;
    s.components = 1;
    s.times = {1, 3};
    s.values = {0, 10, 4, -2, 20, 0};  // key 0: in 0, v 10, out 4; key 1: in −2, v 20, out 0
    float out = 0;
    // t = 2: u = 0.5, dt = 2: 0.5·10 + 0.125·2·4 + 0.5·20 − 0.125·2·(−2) = 5 + 1 + 10 + 0.5.
    sample(s, 2.0f, false, &out);
    EXPECT_NEAR(out, 16.5f, kTol);
    sample(s, 0.0f, false, &out);
    EXPECT_NEAR(out, 10.0f, kTol);
    s.interpolation = GltfInterpolation::Step;
    s.values = {10, 20};
    sample(s, 2.9f, false, &out);
    EXPECT_EQ(out, 10.0f);
    sample(s, 3.0f, false, &out);
    EXPECT_EQ(out, 20.0f);
    // Cubic rotations come out normalised.
    GltfSampler r;
    r.interpolation = GltfInterpolation::CubicSpline;
    r.components = 4;
    r.times = {0, 1};
    r.values = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0};
    float q[4];
    sample(r, 0.5f, true, q);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0f, kTol);
    EXPECT_NEAR(q[2], kS45, kTol);  // equal parts of identity and 180° about Z, normalised
}

TEST(Gltf, PlayModes) {
    EXPECT_DOUBLE_EQ(clip_time(2.5, 2.0, {PlayMode::Loop}), 0.5);
    EXPECT_DOUBLE_EQ(clip_time(-0.5, 2.0, {PlayMode::Loop}), 1.5);
    EXPECT_DOUBLE_EQ(clip_time(2.5, 2.0, {PlayMode::Once}), 2.0);
    EXPECT_DOUBLE_EQ(clip_time(-1.0, 2.0, {PlayMode::Once}), 0.0);
    EXPECT_DOUBLE_EQ(clip_time(2.5, 2.0, {PlayMode::PingPong}), 1.5);
    EXPECT_DOUBLE_EQ(clip_time(4.5, 2.0, {PlayMode::PingPong}), 0.5);
    EXPECT_DOUBLE_EQ(clip_time(9.0, 2.0, {PlayMode::Hold, 0.7}), 0.7);
    EXPECT_DOUBLE_EQ(clip_time(9.0, 2.0, {PlayMode::Hold, 5.0}), 2.0);
    // By name with a play mode: "all" lasts 2 s, looping 3.0 plays 1.0.
    const GltfPoser poser(parse(sampler_node()));
    expect_near(poser.pose("all", 3.0, {PlayMode::Loop}).positions[0], {0.5f, 5, -2}, "loop");
    test::expect_error([&] { poser.pose("al", 0.0); },
                       {"test.gltf: animation 'al' not found; clips: all"});
}

// SimpleSkin (Khronos glTF-Sample-Models, CC0): two joints, the second rotated about Z by the
// keyframes (0,0,0.383,0.924) at 0.5 s and (0,0,0.707,0.707) at 1.0 and 1.5 s.
TEST(Gltf, KhronosSimpleSkin) {
    const auto asset = std::make_shared<const GltfAsset>(
        load_gltf(std::string(MSTAMP_TEST_DATA) + "/SimpleSkin.gltf"));
    ASSERT_EQ(asset->animations.size(), 1u);
    EXPECT_EQ(asset->animations[0].name, "animation_0");
    EXPECT_NEAR(asset->animations[0].duration, 5.5f, kTol);
    const GltfPoser poser(asset);
    // Both inverse bind matrices are T(0,−1,0); joint 0 sits at (0,1,0), so J0 = I and
    // J1 = T(0,1)·R·T(0,−1). At t = 1.25, R is 90° about Z: (x, y) → (−y, x).
    const Mesh m = poser.pose(0, 1.25);
    ASSERT_EQ(m.positions.size(), 10u);
    expect_near(m.positions[9], {-1, 1.5f, 0}, "vertex 9: (0.5,2) fully on joint 1");
    expect_near(m.positions[4], {-0.25f, 0.75f, 0}, "vertex 4: (-0.5,1) half/half");
    expect_near(m.positions[7], {-0.25f, 1.5f, 0}, "vertex 7: (0.5,1.5) at 0.25/0.75");
    expect_near(m.positions[0], {-0.5f, 0, 0}, "vertex 0 on joint 0");
    // t = 0.25: halfway from identity to the 0.5 s key, slerp is linear in angle.
    const float half = std::atan2(0.383f, 0.924f);  // half of the key's full angle 2·atan2
    const Mesh q = poser.pose(0, 0.25);
    expect_near(
        q.positions[9],
        {0.5f * std::cos(half) - std::sin(half), 0.5f * std::sin(half) + std::cos(half) + 1, 0},
        "vertex 9 at t=0.25");
}

TEST(Gltf, EncodeGlbRoundTripsAndIsDeterministic) {
    const auto asset = parse(sampler_node());
    const std::string a = encode_glb(*asset);
    EXPECT_EQ(a, encode_glb(*asset));
    const GltfPoser poser(parse(a, "roundtrip.glb"));
    const GltfPoser original(asset);
    for (double t : {0.0, 0.5, 1.0, 1.5, 2.5}) {
        const Mesh x = poser.pose(0, t), y = original.pose(0, t);
        for (size_t i = 0; i < x.positions.size(); ++i)
            expect_near(x.positions[i], y.positions[i], "round trip");
    }
    const GltfPoser skin(parse(encode_glb(*parse(two_bone_skin())), "skin.glb"));
    expect_near(skin.pose(0, 1.0).positions[5], {-1, 1.5f, 0}, "skin round trip");
    const GltfPoser cube(parse(encode_glb(*parse(morph_cube())), "cube.glb"));
    expect_near(cube.pose(0, 0.5).positions[7], {1.125f, 1.25f, 1}, "morph round trip");
}

TEST(Gltf, SequenceEvaluatesTheAnimationPerFrame) {
    test::ScratchDir dir;
    write_glb(dir / "anim.glb", *parse(sampler_node()));
    SequenceOptions options;
    options.fps = 4;
    Sequence seq = Sequence::open(dir / "anim.glb", options);
    // Duration 2 s at 4 fps: frames 1..ceil(8)+1 = 9, frame f at (f−1)/4 s.
    EXPECT_EQ(seq.first_frame(), 1);
    EXPECT_EQ(seq.last_frame(), 9);
    const Frame f = seq.frame(7);  // t = 1.5
    ASSERT_EQ(f.size(), 3u);
    EXPECT_TRUE(f.is_mesh());
    EXPECT_TRUE(f.has_normals());
    expect_near(f.positions[1], {0.9375f, 7, 0}, "frame 7");
    EXPECT_TRUE(f.has_velocities());
    options.clip = "walk";
    test::expect_error([&] { Sequence::open(dir / "anim.glb", options); },
                       {"anim.glb: animation 'walk' not found; clips: all"});
    options.clip = "";
    options.fps = 10;  // 20 frames of 0.1 s, plus the frame at t = 0
    EXPECT_EQ(Sequence::open(dir / "anim.glb", options).last_frame(), 21);
}

// ---- bad input ----

std::string with_accessor(const std::string& position_accessor_json, const std::string& mode = "") {
    GltfJson g;
    g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);
    const int bad = g.raw_accessor(position_accessor_json);
    return g.document(
        "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{"
        "\"attributes\":{\"POSITION\":" +
        std::to_string(bad) + "}" + mode + "}]}]");
}

TEST(Gltf, BadInputNamesFileAndObject) {
    // An accessor index past the end.
    GltfJson g;
    g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);
    const std::string out_of_range = g.document(
        "\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":7}}]}"
        "]");
    test::expect_error([&] { parse_gltf(out_of_range, "bad.gltf"); }, {"bad.gltf", "accessor 7"});
    // An accessor reading past its bufferView.
    test::expect_error(
        [&] {
            parse_gltf(
                with_accessor(
                    "{\"bufferView\":0,\"componentType\":5126,\"count\":30,\"type\":\"VEC3\"}"),
                "long.gltf");
        },
        {"long.gltf: mesh 0 primitive 0 POSITION (accessor 1) is out of range"});
    // A bufferView naming a buffer that does not exist.
    GltfJson h;
    const std::string missing_buffer =
        "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":36,\"uri\":\"data:"
        "application/octet-stream;base64," +
        GltfJson::base64(std::string(36, '\0')) +
        "\"}],\"bufferViews\":[{\"buffer\":3,\"byteLength\":36}],\"accessors\":[{\"bufferView\":0,"
        "\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"}],\"nodes\":[{\"mesh\":0}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]}";
    test::expect_error([&] { parse_gltf(missing_buffer, "nobuf.gltf"); }, {"nobuf.gltf", "buffer"});
    // An image in a buffer view that reaches past its buffer (tinygltf does not check it: the
    // gltf fuzzer made it read freed memory); decoded by us after the view is checked.
    const std::string image_view =
        "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":36,\"uri\":\"data:"
        "application/octet-stream;base64," +
        GltfJson::base64(std::string(36, '\0')) +
        "\"}],\"bufferViews\":[{\"buffer\":0,\"byteOffset\":30,\"byteLength\":4000}],"
        "\"images\":[{\"bufferView\":0,\"mimeType\":\"image/png\"}]}";
    test::expect_error([&] { parse_gltf(image_view, "img.gltf"); }, {"img.gltf", "image 0"});
    // An external buffer file that is not there.
    test::ScratchDir dir;
    const std::string external =
        "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":36,\"uri\":\"gone.bin\"}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],\"accessors\":[{\"bufferView\":0,"
        "\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"}],\"nodes\":[{\"mesh\":0}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]}";
    test::write_text(dir / "ext.gltf", external);
    test::expect_error([&] { load_gltf(dir / "ext.gltf"); }, {"ext.gltf", "gone.bin"});
    // Lines are not triangles.
    test::expect_error(
        [&] {
            parse_gltf(
                with_accessor(
                    "{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"}",
                    ",\"mode\":1"),
                "lines.gltf");
        },
        {"lines.gltf: mesh 0 primitive 0: mode 1 is not a triangle mode"});
    // Not JSON at all, and an empty file.
    test::expect_error([&] { parse_gltf("{\"asset\": [1, 2", "broken.gltf"); },
                       {"broken.gltf: cannot parse glTF"});
    test::expect_error([&] { parse_gltf("", "empty.gltf"); }, {"empty.gltf"});
    test::expect_error([&] { load_gltf(dir / "none.glb"); }, {"none.glb: no such file"});
}

TEST(Gltf, SkinWithTooManyJointsIsRefused) {
    GltfJson g;
    const int pos = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);
    const int joints = g.ushorts({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, "VEC4", 4);
    const int weights = g.floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4", 4);
    std::vector<float> identities;
    for (int i = 0; i < 300; ++i)
        identities.insert(identities.end(), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
    const int ibm = g.floats(identities, "MAT4", 16);
    std::string nodes = "{\"mesh\":0,\"skin\":0}", list;
    for (int i = 1; i <= 300; ++i) {
        nodes += ",{}";
        list += (i > 1 ? "," : "") + std::to_string(i);
    }
    const std::string doc =
        g.document("\"nodes\":[" + nodes +
                   "],\"skins\":[{\"name\":\"rig\",\"inverseBindMatrices\":" + std::to_string(ibm) +
                   ",\"joints\":[" + list +
                   "]}],"
                   "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                   std::to_string(pos) + ",\"JOINTS_0\":" + std::to_string(joints) +
                   ",\"WEIGHTS_0\":" + std::to_string(weights) + "}}]}]");
    test::expect_error([&] { parse_gltf(doc, "rig.gltf"); },
                       {"rig.gltf: skin 0 has 300 joints, more than the 256 allowed"});
}

TEST(Gltf, TruncatedFilesFailCleanly) {
    const std::string glb = encode_glb(*parse(two_bone_skin()));
    const std::string json = two_bone_skin();
    int failures = 0;
    for (size_t len = 0; len < glb.size(); len += std::max<size_t>(1, glb.size() / 97)) {
        EXPECT_THROW(parse_gltf(glb.substr(0, len), "cut.glb"), mstamp::Error) << len;
        ++failures;
    }
    for (size_t len = 0; len < json.size(); len += std::max<size_t>(1, json.size() / 97)) {
        EXPECT_THROW(parse_gltf(json.substr(0, len), "cut.gltf"), mstamp::Error) << len;
        ++failures;
    }
    EXPECT_GT(failures, 150);
}

}  // namespace
}  // namespace mstamp::core

namespace mstamp::core {
namespace {

// Every number of the JSON (outside strings) replaced in turn by hostile values: each variant
// must load or fail with mstamp::Error, never crash (run under -DMSTAMP_SANITIZE too).
TEST(Gltf, HostileNumbersFailCleanly) {
    const std::vector<std::string> replacements = {"-1",         "0",    "3",   "100000",
                                                   "4294967295", "1e30", "-2.5"};
    size_t variants = 0, loaded = 0;
    for (const std::string& doc : {two_bone_skin(), morph_cube(), sampler_node()}) {
        std::vector<std::pair<size_t, size_t>> numbers;  // offset, length
        bool in_string = false;
        for (size_t i = 0; i < doc.size(); ++i) {
            const char c = doc[i];
            if (c == '"') in_string = !in_string;
            if (in_string) continue;
            if ((c == '-' || (c >= '0' && c <= '9')) && i > 0 &&
                (doc[i - 1] == ':' || doc[i - 1] == ',' || doc[i - 1] == '[')) {
                size_t j = i + 1;
                while (j < doc.size() && (std::isdigit(uint8_t(doc[j])) || doc[j] == '.' ||
                                          doc[j] == 'e' || doc[j] == '-' || doc[j] == '+'))
                    ++j;
                numbers.emplace_back(i, j - i);
                i = j - 1;
            }
        }
        ASSERT_GT(numbers.size(), 20u);
        for (const auto& [offset, length] : numbers)
            for (const std::string& r : replacements) {
                std::string bad = doc;
                bad.replace(offset, length, r);
                ++variants;
                try {
                    const auto asset =
                        std::make_shared<const GltfAsset>(parse_gltf(bad, "hostile.gltf"));
                    const GltfPoser poser(asset);
                    for (size_t a = 0; a < asset->animations.size(); ++a) poser.pose(int(a), 0.7);
                    poser.rest();
                    ++loaded;
                } catch (const mstamp::Error& e) {
                    EXPECT_NE(std::string(e.what()).find("hostile.gltf"), std::string::npos)
                        << e.what();
                }
            }
    }
    EXPECT_GT(variants, 500u);
    EXPECT_LT(loaded, variants);
}

}  // namespace
}  // namespace mstamp::core

namespace mstamp::core {
namespace {

TEST(Gltf, ExternalBufferFile) {
    test::ScratchDir dir;
    const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    test::write_text(dir / "tri.bin",
                     std::string(reinterpret_cast<const char*>(p.data()), p.size() * 4));
    test::write_text(
        dir / "tri.gltf",
        "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":36,\"uri\":\"tri.bin\"}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],\"accessors\":[{\"bufferView\":0,"
        "\"componentType\":5126,\"count\":3,\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]}],"
        "\"nodes\":[{\"mesh\":0,\"translation\":[0,0,2]}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]}");
    const GltfPoser poser(std::make_shared<const GltfAsset>(load_gltf(dir / "tri.gltf")));
    const Mesh m = poser.rest();
    ASSERT_EQ(m.positions.size(), 3u);
    expect_near(m.positions[2], {0, 1, 2}, "external buffer");
    ASSERT_EQ(m.triangles.size(), 1u);  // no indices: one triangle per three vertices
}

TEST(Gltf, MaterialsAndImagesRoundTrip) {
    GltfAsset a = *parse(sampler_node());
    GltfImage im;
    im.name = "checker";
    im.width = 2;
    im.height = 2;
    im.rgba = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 128, 10, 20, 30, 40};
    a.images.push_back(im);
    GltfMaterial mat;
    mat.name = "paint";
    mat.base_color = {0.5f, 0.25f, 1.0f, 0.75f};
    mat.metallic = 0.2f;
    mat.roughness = 0.6f;
    mat.emissive = {1, 2, 3};
    mat.base_color_texture.image = 0;
    mat.normal_texture.image = 0;
    mat.normal_texture.scale = 0.5f;
    mat.alpha_mode = GltfAlphaMode::Mask;
    mat.alpha_cutoff = 0.3f;
    mat.is_double_sided = true;
    a.materials.push_back(mat);
    a.meshes[0].primitives[0].material = 0;
    a.meshes[0].primitives[0].uvs = {{0, 0}, {1, 0}, {0, 1}};
    const GltfAsset b = parse_gltf(encode_glb(a), "mat.glb");
    ASSERT_EQ(b.images.size(), 1u);
    EXPECT_EQ(b.images[0].width, 2);
    EXPECT_EQ(b.images[0].rgba, im.rgba);  // PNG is lossless, alpha included
    ASSERT_EQ(b.materials.size(), 1u);
    const GltfMaterial& m = b.materials[0];
    EXPECT_EQ(m.name, "paint");
    EXPECT_FLOAT_EQ(m.base_color.a, 0.75f);
    EXPECT_FLOAT_EQ(m.metallic, 0.2f);
    EXPECT_FLOAT_EQ(m.roughness, 0.6f);
    EXPECT_FLOAT_EQ(m.emissive.z, 3.0f);
    EXPECT_EQ(m.base_color_texture.image, 0);
    EXPECT_EQ(m.normal_texture.image, 0);
    EXPECT_FLOAT_EQ(m.normal_texture.scale, 0.5f);
    EXPECT_FALSE(m.emissive_texture.is_present());
    EXPECT_EQ(m.alpha_mode, GltfAlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.alpha_cutoff, 0.3f);
    EXPECT_TRUE(m.is_double_sided);
    const Mesh mesh = GltfPoser(std::make_shared<const GltfAsset>(b)).rest();
    ASSERT_EQ(mesh.parts.size(), 1u);
    EXPECT_EQ(mesh.parts[0].material, 0);
    ASSERT_EQ(mesh.uvs.size(), 3u);
    EXPECT_EQ(mesh.uvs[1], glm::vec2(1, 0));
}

}  // namespace
}  // namespace mstamp::core
