// Transparent shadows (RenderSettings::transparent_shadows): what a shadow ray through a
// dielectric slab carries, against Fresnel's and Beer–Lambert's closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "render/embree_scene.h"
#include "render/microfacet.h"
#include "render/scene.h"
#include "tests/render/test_scenes.h"

namespace mstamp::render {
namespace {

constexpr float kIor = 1.33f;
const glm::vec3 kAbsorption(0.6f, 0.25f, 0.15f);

/// A water slab between z = -0.5 and z = 0.5 (two faces, normals outward), 2 × 2 wide.
SceneDesc slab(bool transparent_shadows) {
    SceneDesc s;
    MaterialDesc water;
    water.name = "water";
    water.type = MaterialDesc::Type::Dielectric;
    water.ior = kIor;
    water.absorption = kAbsorption;
    s.materials = {water};
    s.meshes.push_back(test::quad_mesh({-1, -1, 0.5f}, {2, 0, 0}, {0, 2, 0}, 0));   // front, +z
    s.meshes.push_back(test::quad_mesh({-1, -1, -0.5f}, {0, 2, 0}, {2, 0, 0}, 0));  // back, -z
    s.camera.position = {0, 0, 3};
    s.settings.width = s.settings.height = 4;
    s.settings.transparent_shadows = transparent_shadows;
    return s;
}

float normal_reflectance() {
    const float r = (kIor - 1.0f) / (kIor + 1.0f);
    return r * r;
}

void expect_near(const glm::vec3& got, const glm::vec3& want) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-5f * std::max(1.0f, want[c])) << c;
}

TEST(TransparentShadows, ThroughASlabFresnelTwiceAndAbsorptionAlongItsThickness) {
    const Scene scene(slab(true));
    const float t = 1.0f - normal_reflectance();
    // From outside to outside: in through the front, out through the back, 1 unit inside.
    expect_near(scene.transmittance(Ray{{0.2f, 0.1f, 2}, {0, 0, -1}, 0, 10, 0}), t * t * glm::exp(-kAbsorption));
    // A direction that is not unit length measures the same world distance.
    expect_near(scene.transmittance(Ray{{0.2f, 0.1f, 2}, {0, 0, -4}, 0, 2.5f, 0}), t * t * glm::exp(-kAbsorption));
    // From inside (a floor under water): the half slab to the surface, one crossing.
    expect_near(scene.transmittance(Ray{{0, 0, 0}, {0, 0, 1}, 0, 10, 0}), t * glm::exp(-0.5f * kAbsorption));
    // Stopping before the slab: nothing in the way.
    expect_near(scene.transmittance(Ray{{0, 0, 2}, {0, 0, -1}, 0, 1, 0}), glm::vec3(1.0f));
    // Oblique: Fresnel at that angle in and out (the ray goes on straight, it does not bend),
    // the path inside 1/cos long.
    const glm::vec3 d = glm::normalize(glm::vec3(0.3f, 0, -1));
    const float cos_i = -d.z;
    const float in = 1.0f - fresnel_dielectric(cos_i, kIor), out = 1.0f - fresnel_dielectric(-cos_i, kIor);
    expect_near(scene.transmittance(Ray{{-0.5f, 0, 2}, d, 0, 10, 0}), in * out * glm::exp(-kAbsorption / cos_i));
}

TEST(TransparentShadows, OffADielectricBlocksTheShadowRay) {
    const Scene scene(slab(false));
    expect_near(scene.transmittance(Ray{{0.2f, 0.1f, 2}, {0, 0, -1}, 0, 10, 0}), glm::vec3(0.0f));
    expect_near(scene.transmittance(Ray{{0, 0, 2}, {0, 0, -1}, 0, 1, 0}), glm::vec3(1.0f));
}

}  // namespace
}  // namespace mstamp::render
