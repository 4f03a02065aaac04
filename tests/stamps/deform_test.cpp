// Deformers: exact geometry of bend, twist, taper and stretch, their order, normals, and
// deformers on brushes (glTF mid-clip, procedural) and in pose keys.
#include "stamps/deform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/error.h"
#include "core/frame.h"
#include "stamps/gltf_brush.h"
#include "stamps/leaf_brush.h"
#include "stamps/spring_brush.h"

namespace mstamp::stamps {
namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kBrushes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/";

/// A closed box [-hx, hx] × [-hy, hy] × [z0, z1], `n` slices along z (outward faces).
core::Mesh box(float hx, float hy, float z0, float z1, int n) {
    core::Mesh m;
    const glm::vec2 ring[4] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
    for (int i = 0; i <= n; ++i) {
        const float z = z0 + (z1 - z0) * float(i) / float(n);
        for (const glm::vec2& c : ring) {
            m.positions.push_back({c.x, c.y, z});
            m.normals.push_back(glm::normalize(glm::vec3(c.x / hx, c.y / hy, 0.0f)));
        }
    }
    for (uint32_t i = 0; i < uint32_t(n); ++i)
        for (uint32_t k = 0; k < 4; ++k) {
            const uint32_t a = i * 4 + k, b = i * 4 + (k + 1) % 4, c = a + 4, d = b + 4;
            m.triangles.push_back({a, b, d});
            m.triangles.push_back({a, d, c});
        }
    const uint32_t top = uint32_t(n) * 4;
    m.triangles.push_back({0, 2, 1});
    m.triangles.push_back({0, 3, 2});
    m.triangles.push_back({top, top + 1, top + 2});
    m.triangles.push_back({top, top + 2, top + 3});
    return m;
}

DeformFrame frame_z(double s0, double s1, glm::vec3 pivot = glm::vec3(0.0f)) {
    DeformFrame f;
    f.forward = {0, 0, 1};
    f.up = {0, 1, 0};
    f.pivot = pivot;
    f.s0 = s0;
    f.s1 = s1;
    return f;
}

double volume(const core::Mesh& m) {
    double v = 0.0;
    for (const glm::uvec3& t : m.triangles)
        v += glm::dot(glm::dvec3(m.positions[t.x]),
                      glm::cross(glm::dvec3(m.positions[t.y]), glm::dvec3(m.positions[t.z])));
    return v / 6.0;
}

bool same_bits(const core::Mesh& a, const core::Mesh& b) {
    auto eq = [](const auto& x, const auto& y) {
        return x.size() == y.size() &&
               (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
    };
    return eq(a.positions, b.positions) && eq(a.normals, b.normals) && eq(a.tangents, b.tangents) &&
           eq(a.uvs, b.uvs) && eq(a.triangles, b.triangles);
}

TEST(Deform, BendPutsTheTipOnTheArc) {
    // A thin bar from z = -1 to z = 1, pivot at its base: bend π/2 turns it into a quarter
    // circle of radius L/(π/2) curving towards +Y.
    const double L = 2.0;
    core::Mesh bar = box(0.01f, 0.01f, -1.0f, 1.0f, 32);
    deform(bar, frame_z(-1.0, 1.0, {0, 0, -1}), Deformation{.bend = kPi / 2});
    const double r = L / (kPi / 2);
    // The tip's centre: mean of the last ring.
    glm::dvec3 tip(0.0);
    for (size_t i = bar.positions.size() - 4; i < bar.positions.size(); ++i) tip += glm::dvec3(bar.positions[i]);
    tip /= 4.0;
    EXPECT_NEAR(tip.z, -1.0 + r, 1e-5 * L);
    EXPECT_NEAR(tip.y, r, 1e-5 * L);
    EXPECT_NEAR(tip.x, 0.0, 1e-5 * L);
    // Every vertex of the centre line keeps its arc length: its distance from the arc centre
    // (0, r, -1) is r − u.
    for (size_t i = 0; i < bar.positions.size(); ++i) {
        const glm::dvec3 p(bar.positions[i]);
        const double d = glm::length(glm::dvec2(p.y - r, p.z + 1.0));
        EXPECT_NEAR(d, r - (i % 4 >= 2 ? 0.01 : -0.01), 1e-5) << i;
    }
}

TEST(Deform, BendAxisTurnsThePlaneAboutForward) {
    core::Mesh a = box(0.01f, 0.01f, 0.0f, 2.0f, 8);
    deform(a, frame_z(0.0, 2.0), Deformation{.bend = 1.0, .bend_axis = kPi / 2});
    // Up (+Y) turned by π/2 about +Z is −X: the bar curls towards −X.
    const glm::vec3 tip = a.positions.back();
    EXPECT_LT(tip.x, -0.3f);
    EXPECT_NEAR(tip.y, 0.01f, 1e-5f);
}

TEST(Deform, TwistRotatesAboutForwardInProportion) {
    const core::Mesh rest = box(0.5f, 0.25f, 0.0f, 2.0f, 4);
    core::Mesh m = rest;
    const double twist = kPi / 2;
    deform(m, frame_z(0.0, 2.0), Deformation{.twist = twist});
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3 p = rest.positions[i];
        const glm::quat q = glm::angleAxis(float(twist * double(p.z) / 2.0), glm::vec3(0, 0, 1));
        const glm::vec3 want = q * p;
        EXPECT_NEAR(m.positions[i].x, want.x, 1e-6f) << i;
        EXPECT_NEAR(m.positions[i].y, want.y, 1e-6f) << i;
        EXPECT_NEAR(m.positions[i].z, want.z, 1e-6f) << i;
    }
}

TEST(Deform, TaperScalesTheCrossSection) {
    const core::Mesh rest = box(0.5f, 0.25f, 1.0f, 3.0f, 4);
    core::Mesh m = rest;
    deform(m, frame_z(1.0, 3.0), Deformation{.taper = -0.5});
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3 p = rest.positions[i];
        const float g = 1.0f - 0.5f * (p.z - 1.0f) / 2.0f;
        EXPECT_NEAR(m.positions[i].x, g * p.x, 1e-6f) << i;
        EXPECT_NEAR(m.positions[i].y, g * p.y, 1e-6f) << i;
        EXPECT_FLOAT_EQ(m.positions[i].z, p.z) << i;
    }
}

TEST(Deform, StretchKeepsVolume) {
    const core::Mesh rest = box(0.5f, 0.25f, -1.0f, 1.5f, 3);
    for (double k : {0.25, 0.8, 1.7, 4.0}) {
        core::Mesh m = rest;
        deform(m, frame_z(-1.0, 1.5, {0, 0, 0.5f}), Deformation{.stretch = k});
        EXPECT_NEAR(volume(m) / volume(rest), 1.0, 1e-4) << k;
        // Along forward about the pivot (z = 0.5).
        EXPECT_NEAR(m.positions.back().z, 0.5 + k * 1.0, 1e-5) << k;
    }
}

TEST(Deform, OrderIsStretchTaperTwistBend) {
    const core::Mesh rest = box(0.3f, 0.2f, -1.0f, 1.0f, 16);
    const DeformFrame f = frame_z(-1.0, 1.0, {0, 0, -0.5f});
    const Deformation all{.stretch = 1.5, .taper = 0.4, .twist = 0.9, .bend = 1.2, .bend_axis = 0.3};
    core::Mesh together = rest;
    deform(together, f, all);
    // One at a time, in the documented order; after the stretch the extent is the stretched one.
    core::Mesh steps = rest;
    deform(steps, f, Deformation{.stretch = 1.5});
    const DeformFrame g = frame_z(-0.5 + 1.5 * (-1.0 + 0.5), -0.5 + 1.5 * (1.0 + 0.5), {0, 0, -0.5f});
    deform(steps, g, Deformation{.taper = 0.4});
    deform(steps, g, Deformation{.twist = 0.9});
    deform(steps, g, Deformation{.bend = 1.2, .bend_axis = 0.3});
    for (size_t i = 0; i < rest.positions.size(); ++i) {
        EXPECT_NEAR(together.positions[i].x, steps.positions[i].x, 1e-5f) << i;
        EXPECT_NEAR(together.positions[i].y, steps.positions[i].y, 1e-5f) << i;
        EXPECT_NEAR(together.positions[i].z, steps.positions[i].z, 1e-5f) << i;
        EXPECT_GT(glm::dot(together.normals[i], steps.normals[i]), 1.0f - 1e-5f) << i;
    }
    // Another order (bend first, then twist) gives another shape.
    core::Mesh other = rest;
    deform(other, f, Deformation{.bend = 1.2, .bend_axis = 0.3});
    deform(other, f, Deformation{.twist = 0.9});
    float most = 0.0f;
    core::Mesh ordered = rest;
    deform(ordered, f, Deformation{.twist = 0.9, .bend = 1.2, .bend_axis = 0.3});
    for (size_t i = 0; i < rest.positions.size(); ++i)
        most = std::max(most, glm::length(other.positions[i] - ordered.positions[i]));
    EXPECT_GT(most, 0.05f);
}

TEST(Deform, NormalsStayPerpendicularToTheDeformedSurface) {
    // A smooth tube: its vertex normals are the surface's; after deforming they must match the
    // deformed faces' normals (the mean over a vertex's faces) and keep pointing outward.
    core::Mesh m;
    const int rings = 64, sides = 32;
    for (int i = 0; i <= rings; ++i)
        for (int k = 0; k < sides; ++k) {
            const float a = float(2 * kPi * k / sides), z = -1.0f + 2.0f * float(i) / rings;
            m.positions.push_back({0.3f * std::cos(a), 0.3f * std::sin(a), z});
            m.normals.push_back({std::cos(a), std::sin(a), 0.0f});
        }
    for (uint32_t i = 0; i < uint32_t(rings); ++i)
        for (uint32_t k = 0; k < uint32_t(sides); ++k) {
            const uint32_t a = i * sides + k, b = i * sides + (k + 1) % sides, c = a + sides, d = b + sides;
            m.triangles.push_back({a, b, d});
            m.triangles.push_back({a, d, c});
        }
    deform(m, frame_z(-1.0, 1.0), Deformation{.stretch = 1.3, .taper = 0.5, .twist = 1.5, .bend = 2.0, .bend_axis = 0.7});
    std::vector<glm::vec3> face_sum(m.positions.size(), glm::vec3(0.0f));
    for (const glm::uvec3& t : m.triangles) {
        const glm::vec3 n = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
        for (int j = 0; j < 3; ++j) face_sum[t[j]] += n;
    }
    // Interior rings only (the end rings have one-sided faces).
    for (size_t i = sides; i < m.positions.size() - sides; ++i)
        EXPECT_GT(glm::dot(glm::normalize(face_sum[i]), m.normals[i]), 0.995f) << i;
}

TEST(Deform, IdentityLeavesTheMeshBitForBit) {
    const core::Mesh rest = box(0.3f, 0.2f, -1.0f, 1.0f, 4);
    core::Mesh m = rest;
    deform(m, frame_z(-1.0, 1.0), Deformation{});
    EXPECT_TRUE(same_bits(m, rest));
    // bend_axis alone does nothing (there is no bend to orient).
    deform(m, frame_z(-1.0, 1.0), Deformation{.bend_axis = 1.0});
    EXPECT_TRUE(same_bits(m, rest));
}

TEST(BrushDeformers, GltfMidClipEqualsTheDeformedUndeformedPose) {
    const GltfBrush fish(kBrushes + "fish.glb");
    const int swim = fish.clip_index("swim");
    const std::vector<double> values = fish.param_values({{"bend", 0.6}, {"twist", 0.3}, {"taper", -0.2}});
    const PoseKey key = fish.key(swim, 0.37, {}, values);
    const core::Mesh got = fish.pose(key);
    // The same clip time, undeformed, then deformed by the key's (quantised) values: the same
    // mesh, bit for bit.
    const Deformation d = fish.deformation(key);
    EXPECT_NEAR(d.bend, 0.6, 1.0 / 16);  // bend quantised to 1/8 rad
    EXPECT_NEAR(d.twist, 0.3, 1.0 / 64);
    EXPECT_NEAR(d.taper, -0.2, 1.0 / 128);
    core::Mesh want = fish.poser().pose(swim, fish.key_time(key));
    const BrushFrame& bf = fish.frame();
    DeformFrame f;
    f.forward = bf.forward;
    f.up = bf.up;
    f.pivot = bf.pivot;
    f.s0 = bf.forward_min;
    f.s1 = bf.forward_max;
    deform(want, f, d);
    EXPECT_TRUE(same_bits(got, want));
    const core::Mesh undeformed = fish.poser().pose(swim, fish.key_time(key));
    float moved = 0.0f;
    for (size_t i = 0; i < got.positions.size(); ++i)
        moved = std::max(moved, glm::length(got.positions[i] - undeformed.positions[i]));
    EXPECT_GT(moved, 0.1f);
}

TEST(BrushDeformers, DefaultParametersGiveTheUndeformedPoseBitForBit) {
    const GltfBrush fish(kBrushes + "fish.glb");
    const int swim = fish.clip_index("swim");
    const PoseKey key = fish.key(swim, 0.37);
    EXPECT_TRUE(same_bits(fish.pose(key), fish.poser().pose(swim, fish.key_time(key))));
    const PoseKey explicit_zero = fish.key(swim, 0.37, {}, fish.param_values({{"bend", 0.0}, {"stretch", 1.0}}));
    EXPECT_TRUE(explicit_zero == key);
    const LeafBrush leaf(LeafBrush::Shape::Leaf);
    EXPECT_TRUE(same_bits(leaf.pose(leaf.key(-1, 0.0, {}, leaf.param_values({{"curl", 0.5}}))),
                          LeafBrush::build(LeafBrush::Shape::Leaf, 0.5)));
}

TEST(BrushDeformers, EveryBrushTakesTheDeformerNames) {
    const GltfBrush fish(kBrushes + "fish.glb");
    const SpringBrush spring;
    const LeafBrush petal(LeafBrush::Shape::Petal);
    for (const Brush* b : std::initializer_list<const Brush*>{&fish, &spring, &petal})
        for (const char* name : {"stretch", "taper", "twist", "bend", "bend_axis"})
            EXPECT_NO_THROW(b->param_values({{name, 0.5}})) << b->name() << " " << name;
    EXPECT_THROW(fish.param_values({{"coils", 3.0}}), Error);
}

TEST(BrushDeformers, NearlyEqualParametersShareOneKey) {
    const GltfBrush fish(kBrushes + "fish.glb");
    const PoseKey a = fish.key(0, 0.2, {}, fish.param_values({{"bend", 0.500}}));
    const PoseKey b = fish.key(0, 0.2, {}, fish.param_values({{"bend", 0.53}}));
    const PoseKey c = fish.key(0, 0.2, {}, fish.param_values({{"bend", 0.650}}));
    EXPECT_TRUE(a == b);
    EXPECT_FALSE(a == c);
    // Without a bend its axis does not matter; an axis wraps a full turn.
    EXPECT_TRUE(fish.key(0, 0.2, {}, fish.param_values({{"bend_axis", 1.0}})) == fish.key(0, 0.2));
    EXPECT_TRUE(fish.key(0, 0.2, {}, fish.param_values({{"bend", 0.5}, {"bend_axis", 0.5}})) ==
                fish.key(0, 0.2, {}, fish.param_values({{"bend", 0.5}, {"bend_axis", 0.5 + 2 * kPi}})));
}

TEST(BrushDeformers, SpringBendsInThePlaneOfItsAxisAngle) {
    // Spring: bend_axis turns its bend (towards +X at 0) about its own axis +Y, right-handed:
    // at π/2 the axis bends towards −Z.
    // The axis end at bend 1 is (H/β)(1 − cos β, sin β) − (0, 0.8) in the XY plane; turned, it
    // is at (0, y, −x); the top cap centre lies on the coil, 0.3 from it.
    const glm::vec3 end(1.6f * (1.0f - std::cos(1.0f)), 1.6f * std::sin(1.0f) - 0.8f, 0.0f);
    const core::Mesh flat = SpringBrush::build(5, 1, 1.0, 0, 0, 0.0);
    const core::Mesh turned = SpringBrush::build(5, 1, 1.0, 0, 0, kPi / 2);
    EXPECT_NEAR(glm::length(flat.positions.back() - end), 0.3f, 1e-3f);
    EXPECT_NEAR(glm::length(turned.positions.back() - glm::vec3(0.0f, end.y, -end.x)), 0.3f, 1e-3f);
    // Taper widens the coils towards the top.
    const core::Mesh tapered = SpringBrush::build(5, 1, 0, 0, 1.0, 0);
    const core::Bounds rest = core::bounds_of(SpringBrush::build(5, 1, 0, 0, 0, 0).positions);
    const core::Bounds wide = core::bounds_of(tapered.positions);
    EXPECT_GT(wide.max.x - wide.min.x, 1.5f * (rest.max.x - rest.min.x));
}

}  // namespace
}  // namespace mstamp::stamps
