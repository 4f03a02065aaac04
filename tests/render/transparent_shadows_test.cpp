// Transparent shadows (RenderSettings::transparent_shadows) and media: what a shadow ray
// through a dielectric slab carries, against Fresnel's and Beer–Lambert's closed forms, the
// medium stack, and absorption along every segment of a path inside water.
#include <gtest/gtest.h>

#include <cmath>

#include "render/embree_scene.h"
#include "render/microfacet.h"
#include "render/renderer.h"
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

/// The media of a point inside the slab's water (its material, found by a ray at the slab).
MediumStack in_water(const Scene& scene) {
    SurfacePoint sp;
    EXPECT_TRUE(scene.intersect(Ray{{0, 0, 2}, {0, 0, -1}, 0, 10, 0}, sp));
    MediumStack media;
    media.enter(sp.material);
    return media;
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
    expect_near(scene.transmittance(Ray{{0, 0, 0}, {0, 0, 1}, 0, 10, 0}, in_water(scene)),
                t * glm::exp(-0.5f * kAbsorption));
    // The same ray not told it starts in the water: only the crossing.
    expect_near(scene.transmittance(Ray{{0, 0, 0}, {0, 0, 1}, 0, 10, 0}), glm::vec3(t));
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

TEST(MediumStack, InnermostLastLeavingWhereverItIs) {
    const Scene scene(slab(true));
    const MediumStack water = in_water(scene);
    const Material* w = water.inner();
    ASSERT_NE(w, nullptr);
    MediumStack m;
    EXPECT_EQ(m.inner(), nullptr);
    expect_near(m.attenuation(std::numeric_limits<float>::infinity()), glm::vec3(1.0f));
    m.enter(w);
    expect_near(m.attenuation(2.0f), glm::exp(-2.0f * kAbsorption));
    expect_near(m.attenuation(std::numeric_limits<float>::infinity()), glm::vec3(0.0f));
    const Material* other = reinterpret_cast<const Material*>(&scene);  // only compared, never read
    m.enter(other);
    EXPECT_EQ(m.inner(), other);
    m.leave(w);  // not the innermost: still taken off
    EXPECT_EQ(m.inner(), other);
    m.leave(w);  // not inside it any more: nothing changes
    EXPECT_EQ(m.inner(), other);
    m.leave(other);
    EXPECT_EQ(m.inner(), nullptr);
    for (int i = 0; i < 6; ++i) m.enter(w);  // four recorded
    for (int i = 0; i < 4; ++i) m.leave(w);
    EXPECT_EQ(m.inner(), nullptr);
}

// A clear glass block inside the water: a shadow ray from under it to the surface is absorbed
// along the water only, with Fresnel at the four crossings.
TEST(TransparentShadows, AbsorptionOnlyInTheInnermostMedium) {
    SceneDesc s = slab(true);
    MaterialDesc glass;
    glass.name = "glass";
    glass.type = MaterialDesc::Type::Dielectric;
    glass.ior = 1.5f;
    s.materials.push_back(glass);
    s.meshes.push_back(test::quad_mesh({-0.5f, -0.5f, 0.3f}, {1, 0, 0}, {0, 1, 0}, 1));  // top, +z
    s.meshes.push_back(test::quad_mesh({-0.5f, -0.5f, 0.1f}, {0, 1, 0}, {1, 0, 0}, 1));  // bottom, -z
    const Scene scene(std::move(s));
    const float glass_in = 1.0f - fresnel_dielectric(1.0f, 1.5f), glass_out = 1.0f - fresnel_dielectric(-1.0f, 1.5f);
    const float water_out = 1.0f - fresnel_dielectric(-1.0f, kIor);
    // From z = -0.4 up: 0.5 of water, 0.2 of glass, 0.2 of water.
    expect_near(scene.transmittance(Ray{{0, 0, -0.4f}, {0, 0, 1}, 0, 10, 0}, in_water(scene)),
                glass_in * glass_out * water_out * glm::exp(-0.7f * kAbsorption));
    // Beside the block: 0.9 of water.
    expect_near(scene.transmittance(Ray{{0.8f, 0, -0.4f}, {0, 0, 1}, 0, 10, 0}, in_water(scene)),
                water_out * glm::exp(-0.9f * kAbsorption));
}

/// A floor (material 1, grey `albedo`) at z = 0 inside still water (material 0) between
/// z = -0.5 and z = 0.5, `half_size` wide each way, seen from (0, 0, 3) straight down through
/// `fov_degrees`; transparent shadows on, no light yet.
SceneDesc floor_under_water(float half_size, float albedo, const glm::vec3& absorption, float fov_degrees) {
    SceneDesc s;
    MaterialDesc water;
    water.name = "water";
    water.type = MaterialDesc::Type::Dielectric;
    water.ior = kIor;
    water.roughness = 0;  // smooth: no glossy highlight on the surface
    water.absorption = absorption;
    s.materials = {water, test::lambert(glm::vec3(albedo), "floor")};
    const float w = 2 * half_size;
    s.meshes.push_back(test::quad_mesh({-half_size, -half_size, 0.5f}, {w, 0, 0}, {0, w, 0}, 0));   // surface, +z
    s.meshes.push_back(test::quad_mesh({-half_size, -half_size, -0.5f}, {0, w, 0}, {w, 0, 0}, 0));  // bottom, -z
    s.meshes.push_back(test::quad_mesh({-half_size, -half_size, 0}, {w, 0, 0}, {0, w, 0}, 1));       // the floor
    s.camera.position = {0, 0, 3};
    s.camera.look_at = {0, 0, 0};
    s.camera.up = {0, 1, 0};
    s.camera.fov_degrees = fov_degrees;
    s.settings.width = s.settings.height = 8;
    s.settings.transparent_shadows = true;
    return s;
}

// A white floor half a unit under still water, seen from straight above and lit by a sun
// straight above: light goes down through the water and comes back up, so the floor's red
// (absorbed) against its green (not) is exp(−2·σ·0.5). Absorbing only the way up gave
// exp(−σ·0.5). Paths stop at the floor's direct light (max_depth 2), so nothing else enters.
TEST(Media, AnObjectInsideWaterIsAbsorbedOnTheWayInAndOut) {
    const float sigma = std::log(2.0f) / 0.5f;  // half the red left after 0.5
    SceneDesc s = floor_under_water(5, 0.8f, {sigma, 0, 0}, 6);
    SunDesc sun;
    sun.direction = {0, 0, -1};
    sun.angular_diameter_degrees = 0;
    s.suns = {sun};
    s.settings.samples = 32;
    s.settings.max_depth = 2;
    const Film film = render(Scene(std::move(s)));
    double red = 0, green = 0;
    for (size_t i = 0; i < film.rgba.size(); i += 4) {
        red += double(film.rgba[i]);
        green += double(film.rgba[i + 1]);
    }
    ASSERT_GT(green, 0);
    EXPECT_NEAR(red / green, 0.25, 0.005);
}

/// Unpolarised Fresnel reflectance of light inside water (index n) meeting its surface at angle
/// θ from the normal, on its way out: 1 beyond the critical angle.
double reflectance_leaving_water(double theta, double n) {
    const double sin_t = n * std::sin(theta);
    if (sin_t >= 1) return 1;
    const double ci = std::cos(theta), ct = std::sqrt(1 - sin_t * sin_t);
    const double rs = (n * ci - ct) / (n * ci + ct), rp = (ci - n * ct) / (ci + n * ct);
    return 0.5 * (rs * rs + rp * rp);
}

// A grey floor under still water in a uniform sky, seen from straight above. With transparent
// shadows the floor's light sample sees the sky straight through the surface: its irradiance is
// E = 2πK ∫ (1 − R(θ)) cos θ sin θ dθ, R the reflectance from inside (1 past the critical
// angle); the camera sees R₀K reflected and, refracted in and out, (1 − R₀)/n² · ρ/π · E. The
// floor's bounce that refracts out through the surface reaches the same sky: counted again, as
// it was before, the pixel came out 0.290 against 0.166. Paths end at depth 3, past the bounce
// off the surface's underside, so nothing else enters.
TEST(TransparentShadows, SkySeenThroughWaterIsCountedOnce) {
    const double rho = 0.5, sky = 1.0, n = kIor;
    SceneDesc s = floor_under_water(50, float(rho), glm::vec3(0.0f), 2);
    s.environment.type = EnvironmentDesc::Type::Constant;
    s.environment.color = glm::vec3(float(sky));
    s.settings.samples = 256;
    s.settings.max_depth = 3;
    const Film film = render(Scene(std::move(s)));
    double mean = 0;
    for (size_t i = 0; i < film.rgba.size(); i += 4) mean += double(film.rgba[i + 1]);
    mean /= double(film.rgba.size() / 4);

    double irradiance = 0;
    const int steps = 20000;
    for (int k = 0; k < steps; ++k) {
        const double theta = (k + 0.5) * (M_PI / 2) / steps;
        irradiance += (1 - reflectance_leaving_water(theta, n)) * std::cos(theta) * std::sin(theta);
    }
    irradiance *= 2 * M_PI * sky * (M_PI / 2) / steps;
    const double r0 = std::pow((n - 1) / (n + 1), 2);
    const double expected = r0 * sky + (1 - r0) / (n * n) * rho / M_PI * irradiance;
    std::printf("floor under water: %.4f, expected %.4f\n", mean, expected);
    EXPECT_NEAR(mean / expected, 1.0, 0.02);
}

}  // namespace
}  // namespace mstamp::render
