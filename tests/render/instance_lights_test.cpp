// Emissive prototypes placed by instances (glowing stamps) are light-sampled like emissive world
// meshes: the same light as a world mesh gives the same image with the same noise, when the
// instance is scaled, rotated, partly transparent or moving over the shutter.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "render/renderer.h"
#include "render/scene.h"
#include "tests/render/test_scenes.h"

namespace mstamp::render {
namespace {

MaterialDesc glow() {
    MaterialDesc m = test::lambert(vec3(0.0f), "glow");
    m.emission = vec3(4.0f);
    return m;
}

/// A grey floor at z = 0 seen from above and aside, lit only by what `add_light` puts above it.
SceneDesc floor_scene() {
    SceneDesc s;
    s.materials = {test::lambert(vec3(0.5f), "floor"), glow()};
    s.meshes.push_back(test::quad_mesh({-4, -4, 0}, {8, 0, 0}, {0, 8, 0}, 0));
    s.camera.position = {0, -5, 3};
    s.camera.look_at = {0, 0, 0};
    s.camera.up = {0, 0, 1};
    s.camera.fov_degrees = 50;
    s.settings.width = 24;
    s.settings.height = 16;
    s.settings.max_depth = 2;  // direct light: light sampling and BSDF sampling, MIS-weighted
    return s;
}

/// A 1 × 1 square facing down at height 2 over the origin, as a world mesh.
SceneDesc world_light() {
    SceneDesc s = floor_scene();
    s.meshes.push_back(test::quad_mesh({-0.5f, -0.5f, 2}, {0, 1, 0}, {1, 0, 0}, 1));
    return s;
}

/// The same square as an instance of a 2 × 0.5 card in its prototype's space, scaled by
/// (0.5, 2, 1) and turned a quarter about its normal: the same light in the world.
SceneDesc instanced_light(float opacity = 1) {
    SceneDesc s = floor_scene();
    PrototypeDesc p;
    p.name = "card";
    p.meshes.push_back(test::quad_mesh({-1, -0.25f, 0}, {0, 0.5f, 0}, {2, 0, 0}, 1));
    s.prototypes.push_back(p);
    InstanceDesc inst;
    inst.transform = glm::translate(glm::mat4(1.0f), vec3(0, 0, 2)) *
                     glm::rotate(glm::mat4(1.0f), 0.5f * kPi, vec3(0, 0, 1)) *
                     glm::scale(glm::mat4(1.0f), vec3(0.5f, 2.0f, 1.0f));
    inst.opacity = opacity;
    s.instances.push_back(inst);
    return s;
}

Film render_with(SceneDesc s, int samples, uint32_t seed = 1) {
    s.settings.samples = samples;
    s.settings.seed = seed;
    return render(Scene(std::move(s)));
}

double mean_of(const Film& f) {
    double sum = 0;
    for (size_t i = 0; i < f.rgba.size(); i += 4) sum += double(f.rgba[i]);
    return sum / double(f.rgba.size() / 4);
}

/// Root-mean-square difference of the red channel, relative to the reference's mean.
double relative_rms(const Film& a, const Film& reference) {
    double sum = 0;
    for (size_t i = 0; i < a.rgba.size(); i += 4) {
        const double d = double(a.rgba[i]) - double(reference.rgba[i]);
        sum += d * d;
    }
    return std::sqrt(sum / double(a.rgba.size() / 4)) / mean_of(reference);
}

TEST(InstanceLights, AnEmissiveInstanceLightsLikeTheSameWorldMesh) {
    const Film reference = render_with(world_light(), 1024, 7);
    const Film world = render_with(world_light(), 32);
    const Film instanced = render_with(instanced_light(), 32);
    EXPECT_NEAR(mean_of(instanced), mean_of(reference), 0.01 * mean_of(reference));
    // Light-sampled like the world mesh: about its noise (found by BSDF rays alone, it was
    // several times more).
    EXPECT_LT(relative_rms(instanced, reference), 1.25 * relative_rms(world, reference));
}

TEST(InstanceLights, APartlyTransparentInstanceSendsItsOpacityOfTheLight) {
    const Film reference = render_with(world_light(), 1024, 7);
    const Film half = render_with(instanced_light(0.5f), 64);
    EXPECT_NEAR(mean_of(half), 0.5 * mean_of(reference), 0.015 * mean_of(reference));
}

// A moving light: its image is the average of the light at every time of the shutter (here
// of 16 still ones); light samples placed at shutter open instead would light the wrong side.
TEST(InstanceLights, AMovingInstanceIsSampledWhereItIsAtTheRaysTime) {
    const glm::mat4 base = instanced_light().instances[0].transform;
    SceneDesc moving = instanced_light();
    moving.settings.samples = 256;
    InstanceDesc& inst = moving.instances[0];
    inst.transform = glm::translate(glm::mat4(1.0f), vec3(-1, 0, 0)) * base;
    inst.transform_close = glm::translate(glm::mat4(1.0f), vec3(1, 0, 0)) * base;
    inst.has_motion_blur = true;
    const Film blurred = render(Scene(moving));

    Film average;
    constexpr int kSteps = 16;
    for (int k = 0; k < kSteps; ++k) {
        SceneDesc still = instanced_light();
        const float x = -1.0f + 2.0f * (float(k) + 0.5f) / float(kSteps);
        still.instances[0].transform = glm::translate(glm::mat4(1.0f), vec3(x, 0, 0)) * base;
        const Film f = render_with(still, 64, uint32_t(k + 1));
        if (k == 0) average = f;
        else
            for (size_t i = 0; i < f.rgba.size(); ++i) average.rgba[i] += f.rgba[i];
    }
    for (float& v : average.rgba) v /= float(kSteps);
    EXPECT_NEAR(mean_of(blurred), mean_of(average), 0.015 * mean_of(average));
    // Pixel by pixel: within the two renders' noise (a light left at x = -1 is 30% off).
    EXPECT_LT(relative_rms(blurred, average), 0.06);
}

}  // namespace
}  // namespace mstamp::render
