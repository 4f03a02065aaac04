// Ray origins leaving a surface (offset_ray_origin with the hit's rounding-error bound): far
// from the world origin they neither skip a nearby occluder nor hit their own surface, on
// world meshes, analytic spheres and scaled, rotated instances.
#include <gtest/gtest.h>

#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "render/math.h"
#include "render/scene.h"
#include "tests/render/test_scenes.h"

namespace mstamp::render {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A floor at z = 0 around x = 5000 and a card 0.05 above it: the old offset, 1e-4·(1 + |p|),
// put shadow rays 0.5 above the floor there, past the card, so its contact shadow vanished.
TEST(RayOffset, ContactShadowFarFromTheOrigin) {
    SceneDesc s;
    s.materials = {test::lambert(glm::vec3(0.5f))};
    s.meshes.push_back(test::quad_mesh({4990, -10, 0}, {20, 0, 0}, {0, 20, 0}, 0));
    s.meshes.push_back(test::quad_mesh({4999, -1, 0.05f}, {2, 0, 0}, {0, 2, 0}, 0));
    s.settings.width = s.settings.height = 4;
    const Scene scene(std::move(s));

    SurfacePoint floor;
    ASSERT_TRUE(scene.intersect(Ray{{5000.5f, 0.3f, -10}, {0, 0, 1}, 0, kInf, 0}, floor));
    EXPECT_NEAR(floor.p.z, 0.0f, 1e-6f);
    const vec3 up(0, 0, 1);
    const vec3 origin = offset_ray_origin(floor.p, floor.error, floor.ng, up);
    EXPECT_GT(origin.z, floor.p.z);
    EXPECT_LT(origin.z - floor.p.z, 1e-3f);
    EXPECT_EQ(scene.transmittance(Ray{origin, up, 0, kInf, 0}), vec3(0.0f)) << "the card shadows the floor";
    // Beside the card the sun gets through.
    ASSERT_TRUE(scene.intersect(Ray{{5003.5f, 0.3f, -10}, {0, 0, 1}, 0, kInf, 0}, floor));
    EXPECT_EQ(scene.transmittance(Ray{offset_ray_origin(floor.p, floor.error, floor.ng, up), up, 0, kInf, 0}),
              vec3(1.0f));
}

enum class Shape { WorldMesh, Spheres, Instance };

SceneDesc far_ball(Shape shape, const vec3& center) {
    SceneDesc s;
    s.materials = {test::lambert(glm::vec3(0.5f))};
    s.settings.width = s.settings.height = 4;
    switch (shape) {
        case Shape::WorldMesh: s.meshes.push_back(test::sphere_mesh(center, 2.0f, 24, 48, 0)); break;
        case Shape::Spheres: s.spheres.push_back({"ball", {center}, {2.0f}, 0}); break;
        case Shape::Instance: {
            PrototypeDesc p;
            p.name = "ball";
            p.meshes.push_back(test::sphere_mesh(vec3(0.0f), 1.0f, 24, 48, 0));
            s.prototypes.push_back(p);
            InstanceDesc inst;
            inst.transform = glm::translate(glm::mat4(1.0f), center) *
                             glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(vec3(1, 2, 3))) *
                             glm::scale(glm::mat4(1.0f), vec3(2.0f, 0.5f, 1.3f));
            s.instances.push_back(inst);
            break;
        }
    }
    return s;
}

// Rays leave a convex ball from points all over it: outwards, down to grazing, they must not
// hit it again; steeply inwards they must cross it and hit its far side, not their own facet.
void expect_no_self_hits(Shape shape, const vec3& center) {
    const Scene scene(far_ball(shape, center));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    int hits = 0, self_hits = 0, short_chords = 0;
    for (int i = 0; i < 2000; ++i) {
        const vec3 toward = -sample_uniform_sphere({u(rng), u(rng)});
        const vec3 eye = center - 10.0f * toward;
        SurfacePoint sp;
        if (!scene.intersect(Ray{eye, toward, 0, kInf, 0}, sp)) continue;
        ++hits;
        const ShadingFrame frame(sp.ng);
        vec3 local = sample_cosine_hemisphere({u(rng), u(rng)});
        local.z = std::max(local.z, 0.05f);
        const vec3 out = frame.to_world(glm::normalize(local));
        SurfacePoint again;
        if (scene.intersect(Ray{offset_ray_origin(sp.p, sp.error, sp.ng, out), out, 0, kInf, 0}, again)) ++self_hits;
        // Inwards at least 60° from the surface: the chord is then longer than the ball's
        // smallest radius (a shallower ray may leave through the next facet, a real hit).
        const vec3 in = frame.to_world(-glm::normalize(vec3(local.x, local.y, std::max(local.z, 2.0f))));
        if (!scene.intersect(Ray{offset_ray_origin(sp.p, sp.error, sp.ng, in), in, 0, kInf, 0}, again) ||
            glm::length(again.p - sp.p) < 0.1f)
            ++short_chords;
    }
    EXPECT_GT(hits, 1900);
    EXPECT_EQ(self_hits, 0);
    EXPECT_EQ(short_chords, 0);
}

TEST(RayOffset, NoSelfHitsOnAWorldMeshFarAway) { expect_no_self_hits(Shape::WorldMesh, {1e4f, -3e3f, 2e3f}); }
TEST(RayOffset, NoSelfHitsOnAnAnalyticSphereFarAway) { expect_no_self_hits(Shape::Spheres, {1e4f, -3e3f, 2e3f}); }
TEST(RayOffset, NoSelfHitsOnAScaledRotatedInstanceFarAway) {
    expect_no_self_hits(Shape::Instance, {1e4f, -3e3f, 2e3f});
}
TEST(RayOffset, NoSelfHitsNearTheOrigin) {
    expect_no_self_hits(Shape::WorldMesh, vec3(0.0f));
    expect_no_self_hits(Shape::Spheres, vec3(0.0f));
    expect_no_self_hits(Shape::Instance, vec3(0.0f));
}

// The push is the point's own rounding: relative to its coordinates, thousands of times
// smaller than 1e-4·|p| far out, and never zero.
TEST(RayOffset, PushIsTheRoundingBoundAndNeverZero) {
    const vec3 n(0, 0, 1), up(0, 0, 1);
    const vec3 at_origin = offset_ray_origin(vec3(0.0f), vec3(0.0f), n, up);
    EXPECT_GT(at_origin.z, 0.0f);
    EXPECT_LE(at_origin.z, 2 * kMinRayOffset);
    const vec3 p(0, 0, 1000);
    const vec3 error(0, 0, float_error_gamma(7) * 1000);
    const vec3 o = offset_ray_origin(p, error, n, up);
    EXPECT_GT(o.z - p.z, error.z);
    EXPECT_LT(o.z - p.z, 1e-3f);
    EXPECT_LT(offset_ray_origin(p, error, n, -up).z, p.z) << "leaving on the back side";
}

}  // namespace
}  // namespace mstamp::render
