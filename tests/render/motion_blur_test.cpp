// Motion blur: instances and meshes move between shutter open and close; still ones stay sharp.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <tbb/global_control.h>

#include "core/error.h"
#include "render/motion.h"
#include "render/renderer.h"
#include "render/shot_frame.h"
#include "tests/render/test_scenes.h"

namespace mstamp::render {
namespace {

class SquareBrush final : public stamps::Brush {
public:
    SquareBrush() : Brush("square") {}
    core::Mesh pose_shape(const stamps::PoseKey&) const override {
        core::Mesh m;
        m.positions = {{-0.25f, -0.25f, 0}, {0.25f, -0.25f, 0}, {0.25f, 0.25f, 0}, {-0.25f, 0.25f, 0}};
        m.triangles = {{0, 1, 2}, {0, 2, 3}};
        return m;
    }
};

constexpr int kW = 48, kH = 24;

SceneDesc frame_desc() {
    SceneDesc s;
    s.environment.type = EnvironmentDesc::Type::Constant;
    s.camera.position = {0, 0, 4};
    s.camera.fov_degrees = 40;
    s.settings.width = kW;
    s.settings.height = kH;
    s.settings.samples = 64;
    return s;
}

StampPlacement square(float x, int id) {
    StampPlacement p;
    p.transform = glm::translate(glm::mat4(1.0f), {x, 0, 0});
    p.stamp_id = id;
    return p;
}

// Pixel columns of row `y` whose alpha is strictly between 0 and 1, in [x0, x1).
int partial(const Film& f, int y, int x0, int x1, float lo = 0.02f, float hi = 0.98f) {
    int n = 0;
    for (int x = x0; x < x1; ++x) {
        const float a = f.rgba[4 * (size_t(y) * kW + size_t(x)) + 3];
        if (a > lo && a < hi) ++n;
    }
    return n;
}

// Columns: 8.24 pixels per unit around column 24 (40° vertical field at distance 4).
int column(float x) { return int(24.0f + x * 48.0f / (2 * 2.912f)); }

TEST(MotionBlur, FastStampSmearsAndStillStampStaysSharp) {
    SquareBrush brush;
    ShotAssembler shot({&brush}, {}, test::lambert(vec3(0.8f)));
    const StampPlacement still = square(-1.8f, 1);
    StampPlacement fast = square(-0.5f, 2);
    fast.has_motion_blur = true;
    fast.transform_close = glm::translate(glm::mat4(1.0f), {1.5f, 0, 0});
    const Film film = render(*shot.assemble(frame_desc(), std::vector{still, fast}, "frame 1"));
    const int y = kH / 2;
    // The still square: 4 pixels wide, at most its two edge columns partly covered.
    EXPECT_LE(partial(film, y, 0, column(-1.0f)), 2);
    EXPECT_EQ(film.rgba[4 * (size_t(y) * kW + size_t(column(-1.8f))) + 3], 1.0f);
    // The fast one sweeps 2.5 units; in the middle each pixel is covered a quarter of the time.
    EXPECT_GE(partial(film, y, column(-0.75f), column(1.75f), 0.05f, 0.6f), 12);
    EXPECT_EQ(film.stamp_id[size_t(y) * kW + size_t(column(0.5f))], 2.0f);
    EXPECT_EQ(film.stamp_id[size_t(y) * kW + size_t(column(1.5f))], 2.0f);

    // Control: the same stamp without motion blur is sharp at its shutter-open place.
    fast.has_motion_blur = false;
    const Film sharp = render(*shot.assemble(frame_desc(), std::vector{still, fast}, "frame 1"));
    EXPECT_LE(partial(sharp, y, column(-1.0f), kW), 2);
    EXPECT_EQ(sharp.stamp_id[size_t(y) * kW + size_t(column(1.5f))], -1.0f);
}

TEST(MotionBlur, MovingMeshSmears) {
    SceneDesc s = frame_desc();
    s.materials = {test::lambert(vec3(0.8f))};
    MeshDesc m = test::quad_mesh({-0.5f, -0.25f, 0}, {0.5f, 0, 0}, {0, 0.5f, 0}, 0);
    for (const glm::vec3& p : m.positions) m.positions_close.push_back(p + glm::vec3(2.0f, 0, 0));
    s.meshes = {m};
    const Film film = render(Scene(s));
    EXPECT_GE(partial(film, kH / 2, column(-0.5f), column(2.0f), 0.05f, 0.6f), 12);
    s.meshes[0].positions_close.resize(3);
    EXPECT_THROW(Scene{s}, Error);
}

TEST(MotionBlur, RotationIsInterpolatedAlongTheArcKeepingTheScale) {
    // Stamps are translate · rotate · scale: the same scale at both ends, turned 90° about z.
    const glm::vec3 scale(2.0f, 0.5f, 1.0f);
    const glm::mat4 t = glm::translate(glm::mat4(1.0f), {1, 2, 3});
    const glm::mat4 a = glm::scale(t, scale);
    const glm::mat4 b = glm::scale(glm::rotate(t, 1.5707964f, glm::vec3(0, 0, 1)), scale);
    const TrsTransform ta = decompose_trs(a, "a"), tb = decompose_trs(b, "b");
    const glm::mat4 a0 = interpolate_trs(ta, tb, 0.0f), b1 = interpolate_trs(ta, tb, 1.0f);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            EXPECT_NEAR(a0[c][r], a[c][r], 1e-5f);
            EXPECT_NEAR(b1[c][r], b[c][r], 1e-5f);
        }
    // Halfway the axes are rotated 45° and keep their lengths (matrix lerp would shrink them).
    const glm::mat4 h = interpolate_trs(ta, tb, 0.5f);
    EXPECT_NEAR(glm::length(glm::vec3(h[0])), 2.0f, 1e-5f);
    EXPECT_NEAR(glm::length(glm::vec3(h[1])), 0.5f, 1e-5f);
    EXPECT_NEAR(h[0][0], 2.0f * std::cos(0.7853982f), 1e-5f);
    // Mirroring survives; skew and projection are refused.
    const glm::mat4 mirror = glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1));
    EXPECT_NEAR(interpolate_trs(decompose_trs(mirror, "m"), decompose_trs(mirror, "m"), 0.3f)[0][0], -1.0f, 1e-6f);
    glm::mat4 skew(1.0f);
    skew[1][0] = 0.5f;
    EXPECT_THROW(decompose_trs(skew, "skew"), Error);
    glm::mat4 projective(1.0f);
    projective[0][3] = 0.1f;
    EXPECT_THROW(decompose_trs(projective, "projective"), Error);
}

TEST(MotionBlur, StillQuaternionInstanceMatchesTheMatrixInstance) {
    // Open == close through Embree's quaternion path must place the stamp exactly where the
    // plain matrix does (checks the quaternion order and translate · rotate · scale).
    SquareBrush brush;
    ShotAssembler shot({&brush}, {}, test::lambert(vec3(0.8f)));
    StampPlacement p = square(0, 3);
    p.transform = glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), {0.6f, -0.3f, 0.2f}), 0.9f,
                                         glm::normalize(glm::vec3(1, 2, 3))),
                             glm::vec3(2.5f, 1.2f, 1.0f));
    SceneDesc desc = frame_desc();
    desc.settings.samples = 1;
    const Film matrix = render(*shot.assemble(desc, std::vector{p}, "frame 1"));
    p.has_motion_blur = true;
    p.transform_close = p.transform;
    const Film quaternion = render(*shot.assemble(desc, std::vector{p}, "frame 1"));
    EXPECT_EQ(matrix.stamp_id, quaternion.stamp_id);
    int covered = 0;
    for (size_t i = 0; i < matrix.depth.size(); ++i) {
        if (std::isinf(matrix.depth[i])) continue;
        ++covered;
        EXPECT_NEAR(matrix.depth[i], quaternion.depth[i], 1e-4f);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(matrix.normal[3 * i + size_t(c)], quaternion.normal[3 * i + size_t(c)], 1e-4f);
    }
    EXPECT_GT(covered, 20);
}

TEST(MotionBlur, IdenticalForOneAndTwoThreads) {
    SquareBrush brush;
    std::vector<StampPlacement> stamps;
    for (int i = 0; i < 6; ++i) {
        StampPlacement p = square(-2.0f + 0.7f * float(i), i);
        p.has_motion_blur = true;
        p.transform_close = glm::rotate(glm::translate(p.transform, {0.4f, 0.2f, 0}), 0.8f, glm::vec3(0, 0, 1));
        stamps.push_back(p);
    }
    SceneDesc desc = frame_desc();
    desc.settings.samples = 8;
    Film one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        ShotAssembler shot({&brush}, {}, test::lambert(vec3(0.8f)));
        one = render(*shot.assemble(desc, stamps, "frame 1"));
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        ShotAssembler shot({&brush}, {}, test::lambert(vec3(0.8f)));
        two = render(*shot.assemble(desc, stamps, "frame 1"));
    }
    EXPECT_EQ(one.rgba, two.rgba);
    EXPECT_EQ(one.stamp_id, two.stamp_id);
}

}  // namespace
}  // namespace mstamp::render
