// Physics of the whole renderer: white furnace, analytic sun irradiance, environment-map
// importance sampling against quadrature, and a thin-lens / area-light sanity check.
#include <cmath>

#include <gtest/gtest.h>

#include "render/image_io.h"
#include "render/renderer.h"
#include "render/sampler.h"
#include "render/scene.h"
#include "tests/render/test_scenes.h"
#include "tests/test_util.h"

namespace mstamp::render {
namespace {

constexpr double kPiD = 3.14159265358979323846;

// A unit sphere filling most of a small image in a uniform white environment.
SceneDesc furnace(const MaterialDesc& material) {
    SceneDesc s;
    s.materials = {material};
    SphereSetDesc sphere;
    sphere.name = "ball";
    sphere.centers = {{0, 0, 0}};
    sphere.radii = {1};
    s.spheres = {sphere};
    s.environment.type = EnvironmentDesc::Type::Constant;
    s.environment.color = vec3(1.0f);
    s.camera.position = {0, 0, 4};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_degrees = 30;
    s.settings.width = s.settings.height = 24;
    s.settings.samples = 64;
    s.settings.max_depth = 64;
    s.settings.rr_depth = 8;
    return s;
}

// Mean radiance and its spread over the pixels whose camera ray meets the sphere head-on
// (|n·v| above 0.5), where single-scattering microfacet models lose almost no energy.
struct Mean {
    double mean = 0;
    double max_abs_pixel_error = 0;
};
Mean central_mean(const Film& film) {
    Mean m;
    int n = 0;
    for (int y = 0; y < film.height; ++y)
        for (int x = 0; x < film.width; ++x) {
            const double dx = (x + 0.5) / film.width * 2 - 1, dy = (y + 0.5) / film.height * 2 - 1;
            // The sphere spans about ±0.99 of the half-height at 30° fov from distance 4.
            if (dx * dx + dy * dy > 0.35) continue;
            const size_t p = size_t(y) * size_t(film.width) + size_t(x);
            const double v = (double(film.rgba[4 * p]) + double(film.rgba[4 * p + 1]) + double(film.rgba[4 * p + 2])) / 3;
            m.mean += v;
            m.max_abs_pixel_error = std::max(m.max_abs_pixel_error, std::abs(v - 1));
            ++n;
        }
    m.mean /= n;
    return m;
}

TEST(WhiteFurnace, LambertAlbedoOneVanishes) {
    const Film film = render(Scene(furnace(test::lambert(vec3(1.0f)))));
    const Mean m = central_mean(film);
    EXPECT_NEAR(m.mean, 1.0, 0.005);
    EXPECT_LT(m.max_abs_pixel_error, 0.05);
    // Every pixel, silhouette included, is white: the sphere is invisible.
    for (size_t i = 0; i < film.rgba.size(); i += 4) EXPECT_NEAR(film.rgba[i], 1.0f, 0.06f);
}

TEST(WhiteFurnace, RoughDielectricVanishes) {
    MaterialDesc glass;
    glass.type = MaterialDesc::Type::Dielectric;
    glass.ior = 1.5f;
    glass.roughness = 0.3f;
    const Mean m = central_mean(render(Scene(furnace(glass))));
    EXPECT_NEAR(m.mean, 1.0, 0.02);
}

TEST(WhiteFurnace, SmoothWaterVanishes) {
    MaterialDesc water;
    water.type = MaterialDesc::Type::Dielectric;
    water.ior = 1.33f;
    water.roughness = 0;
    const Mean m = central_mean(render(Scene(furnace(water))));
    EXPECT_NEAR(m.mean, 1.0, 0.01);
}

TEST(WhiteFurnace, GltfMetallicZeroAndOne) {
    MaterialDesc mat;
    mat.type = MaterialDesc::Type::MetallicRoughness;
    mat.base_color = vec3(1.0f);
    mat.roughness = 0.3f;
    // Metal with base colour 1 is a white GGX mirror: single scattering loses < 1% here.
    mat.metallic = 1;
    EXPECT_NEAR(central_mean(render(Scene(furnace(mat)))).mean, 1.0, 0.015);
    // The glTF dielectric mix weights the diffuse base by 1 - F(v·h), which is not exactly
    // energy conserving; it stays within 2% of 1 at normal-ish incidence.
    mat.metallic = 0;
    EXPECT_NEAR(central_mean(render(Scene(furnace(mat)))).mean, 1.0, 0.02);
}

// A large Lambert floor seen from straight above, lit only by one sun.
SceneDesc sun_plane(float sun_zenith_degrees, float diameter_degrees, float albedo) {
    SceneDesc s;
    s.materials = {test::lambert(vec3(albedo))};
    s.meshes = {test::quad_mesh({-50, 0, 50}, {100, 0, 0}, {0, 0, -100}, 0)};
    const float t = sun_zenith_degrees * kPi / 180.0f;
    SunDesc sun;
    sun.direction = -vec3(std::sin(t), std::cos(t), 0.0f);
    sun.irradiance = 3.0f;
    sun.angular_diameter_degrees = diameter_degrees;
    s.suns = {sun};
    s.camera.position = {0, 5, 0};
    s.camera.look_at = {0, 0, 0};
    s.camera.up = {0, 0, -1};
    s.camera.fov_degrees = 20;
    s.settings.width = s.settings.height = 16;
    s.settings.samples = 16;
    s.settings.max_depth = 4;
    return s;
}

TEST(Sun, DiffusePlaneRadianceIsAlbedoOverPiTimesIrradianceTimesCosine) {
    for (float zenith : {0.0f, 40.0f, 70.0f})
        for (float diameter : {0.0f, 0.53f, 5.0f}) {
            const float albedo = 0.6f;
            const Film film = render(Scene(sun_plane(zenith, diameter, albedo)));
            double mean = 0;
            for (size_t i = 0; i < film.rgba.size(); i += 4) mean += double(film.rgba[i]);
            mean /= double(film.rgba.size() / 4);
            const double expected = double(albedo) / kPiD * 3.0 * std::cos(double(zenith) * kPiD / 180.0);
            EXPECT_NEAR(mean, expected, 0.01 * expected) << "zenith " << zenith << " diameter " << diameter;
        }
}

TEST(Environment, ImportanceSampledSkyMatchesQuadrature) {
    // An upward-facing Lambert floor under the procedural sky: radiance = ρ/π ∫ L cos θ dω over
    // the upper hemisphere, computed here by quadrature of the sky's own radiance function.
    SceneDesc s = sun_plane(0, 0, 0.5f);
    s.suns.clear();
    s.environment.type = EnvironmentDesc::Type::Sky;
    s.settings.max_depth = 1;
    s.settings.samples = 64;
    const Scene scene(s);
    double integral = 0;
    const int nt = 400, np = 800;
    for (int a = 0; a < nt; ++a)
        for (int b = 0; b < np; ++b) {
            const double t = (a + 0.5) * (kPiD / 2) / nt, p = (b + 0.5) * 2 * kPiD / np;
            const vec3 d(float(std::sin(t) * std::cos(p)), float(std::cos(t)), float(std::sin(t) * std::sin(p)));
            integral += double(luminance(scene.environment().radiance(d))) * std::cos(t) * std::sin(t) *
                        (kPiD / 2 / nt) * (2 * kPiD / np);
        }
    RenderStats stats;
    const Film film = render(scene, &stats);
    double mean = 0;
    for (size_t i = 0; i < film.rgba.size(); i += 4)
        mean += double(luminance(vec3(film.rgba[i], film.rgba[i + 1], film.rgba[i + 2])));
    mean /= double(film.rgba.size() / 4);
    EXPECT_NEAR(mean, 0.5 / kPiD * integral, 0.01 * 0.5 / kPiD * integral);
    // The floor is the last vertex (max_depth 1): its light sample, at full weight, is all of
    // its light, and no ray goes past it: a camera ray and at most one shadow ray per path
    // (none for a sample under the horizon). Casting the next ray made it 3 per path at least.
    EXPECT_LE(stats.rays, 2 * stats.paths);
    EXPECT_GT(stats.rays, stats.paths);
}

TEST(Environment, SampleDensityMatchesPdfAndIntegratesToOne) {
    EnvironmentDesc desc;
    desc.type = EnvironmentDesc::Type::Sky;
    const EnvironmentLight env(desc, "environment");
    double integral = 0;
    const int nt = 300, np = 600;
    for (int a = 0; a < nt; ++a)
        for (int b = 0; b < np; ++b) {
            const double t = (a + 0.5) * kPiD / nt, p = (b + 0.5) * 2 * kPiD / np;
            const vec3 d(float(std::sin(t) * std::cos(p)), float(std::cos(t)), float(std::sin(t) * std::sin(p)));
            integral += double(env.pdf(d)) * std::sin(t) * (kPiD / nt) * (2 * kPiD / np);
        }
    EXPECT_NEAR(integral, 1.0, 0.01);
    Sampler sampler(5);
    for (uint32_t i = 0; i < 256; ++i) {
        sampler.start(0, 0, i);
        LightSample ls;
        ASSERT_TRUE(env.sample(sampler.get_2d(), ls));
        EXPECT_NEAR(ls.pdf, env.pdf(ls.wi), 1e-3f * ls.pdf);
        EXPECT_NEAR(glm::length(ls.wi), 1.0f, 1e-5f);
    }
}

// A lat-long HDR map: dim blue sky, a small very bright patch (a "sun" in the map) and ground.
std::string write_env_map(const test::ScratchDir& dir) {
    Image map;
    map.width = 64;
    map.height = 32;
    map.channels = {"R", "G", "B"};
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x) {
            vec3 c = y < 16 ? vec3(0.2f, 0.3f, 0.6f) : vec3(0.1f, 0.08f, 0.05f);
            if (x >= 40 && x < 43 && y >= 6 && y < 9) c = vec3(400.0f, 380.0f, 300.0f);
            map.pixels.insert(map.pixels.end(), {c.x, c.y, c.z});
        }
    const std::string path = dir / "env.exr";
    write_exr(path, map);
    return path;
}

TEST(Environment, LatLongMapIsImportanceSampledAndMatchesQuadrature) {
    test::ScratchDir dir;
    SceneDesc s = sun_plane(0, 0, 0.5f);
    s.suns.clear();
    s.environment.type = EnvironmentDesc::Type::Map;
    s.environment.path = write_env_map(dir);
    s.environment.rotation_degrees = 30;
    s.settings.max_depth = 1;
    s.settings.samples = 64;
    const Scene scene(s);
    const EnvironmentLight& env = scene.environment();
    // The sampling density integrates to 1, and samples carry their own density.
    double pdf_integral = 0, irradiance = 0;
    const int nt = 512, np = 1024;
    for (int a = 0; a < nt; ++a)
        for (int b = 0; b < np; ++b) {
            const double t = (a + 0.5) * kPiD / nt, p = (b + 0.5) * 2 * kPiD / np;
            const vec3 d(float(std::sin(t) * std::cos(p)), float(std::cos(t)), float(std::sin(t) * std::sin(p)));
            const double dw = std::sin(t) * (kPiD / nt) * (2 * kPiD / np);
            pdf_integral += double(env.pdf(d)) * dw;
            if (d.y > 0) irradiance += double(luminance(env.radiance(d))) * double(d.y) * dw;
        }
    EXPECT_NEAR(pdf_integral, 1.0, 0.01);
    Sampler sampler(9);
    int bright = 0;
    for (uint32_t i = 0; i < 512; ++i) {
        sampler.start(0, 0, i);
        LightSample ls;
        ASSERT_TRUE(env.sample(sampler.get_2d(), ls));
        EXPECT_NEAR(ls.pdf, env.pdf(ls.wi), 2e-3f * ls.pdf);
        if (luminance(ls.radiance) > 50) ++bright;
    }
    // The patch holds most of the map's power, so most samples land on it.
    EXPECT_GT(bright, 256);
    // A Lambert floor under the map: ρ/π × irradiance, within 1%.
    const Film film = render(scene);
    double mean = 0;
    for (size_t i = 0; i < film.rgba.size(); i += 4)
        mean += double(luminance(vec3(film.rgba[i], film.rgba[i + 1], film.rgba[i + 2])));
    mean /= double(film.rgba.size() / 4);
    EXPECT_NEAR(mean, 0.5 / kPiD * irradiance, 0.01 * 0.5 / kPiD * irradiance);
}

TEST(AreaLight, SmallEmitterFollowsInverseSquareLaw) {
    // A 0.1 × 0.1 emitter of radiance Le at height h above a Lambert floor: irradiance below it
    // is ≈ Le · A / h² (A ≪ h²), so the floor's radiance is ρ/π · Le · A / h².
    SceneDesc s = sun_plane(0, 0, 0.5f);
    s.suns.clear();
    MaterialDesc emitter = test::lambert(vec3(0.0f), "light");
    emitter.emission = vec3(100.0f);
    s.materials.push_back(emitter);
    const float h = 2.0f, side = 0.1f;
    s.meshes.push_back(test::quad_mesh({-side / 2, h, -side / 2}, {side, 0, 0}, {0, 0, side}, 1));
    s.camera.fov_degrees = 1;  // look at the spot right under the light
    s.camera.position = {0, 1.5f, 0};
    s.settings.samples = 64;
    const Film film = render(Scene(s));
    double mean = 0;
    for (size_t i = 0; i < film.rgba.size(); i += 4) mean += double(film.rgba[i]);
    mean /= double(film.rgba.size() / 4);
    const double expected = 0.5 / kPiD * 100.0 * double(side * side / (h * h));
    EXPECT_NEAR(mean, expected, 0.01 * expected);
}

}  // namespace
}  // namespace mstamp::render

namespace mstamp::render {
namespace {

TEST(Opacity, HalfOpaqueCardIsStochasticallyTransparentToCameraAndShadowRays) {
    // Camera view: a black card of opacity 0.4 before a white environment shows 0.6 white and
    // alpha 0.4.
    SceneDesc s;
    MaterialDesc card = test::lambert(vec3(0.0f), "card");
    card.opacity = 0.4f;
    s.materials = {card};
    s.meshes = {test::quad_mesh({-5, -5, 0}, {10, 0, 0}, {0, 10, 0}, 0)};
    s.environment.type = EnvironmentDesc::Type::Constant;
    s.camera.position = {0, 0, 3};
    s.settings.width = s.settings.height = 16;
    s.settings.samples = 64;
    Film film = render(Scene(s));
    double rgb = 0, alpha = 0;
    for (size_t i = 0; i < film.rgba.size(); i += 4) {
        rgb += double(film.rgba[i]);
        alpha += double(film.rgba[i + 3]);
    }
    const double n = double(film.rgba.size() / 4);
    EXPECT_NEAR(rgb / n, 0.6, 0.01);
    EXPECT_NEAR(alpha / n, 0.4, 0.01);

    // Shadow view: the same card between a sun and a Lambert floor passes 60% of the sun.
    SceneDesc lit;
    lit.materials = {test::lambert(vec3(0.5f)), card};
    lit.meshes = {test::quad_mesh({-50, 0, 50}, {100, 0, 0}, {0, 0, -100}, 0),
                  test::quad_mesh({-20, 1, 20}, {40, 0, 0}, {0, 0, -40}, 1)};
    SunDesc sun;
    sun.direction = {0, -1, 0};
    sun.irradiance = 3;
    sun.angular_diameter_degrees = 0;
    lit.suns = {sun};
    lit.camera.position = {0, 0.5f, 0};
    lit.camera.look_at = {0, 0, 0};
    lit.camera.up = {0, 0, -1};
    lit.camera.fov_degrees = 20;
    lit.settings.width = lit.settings.height = 8;
    lit.settings.samples = 16;
    lit.settings.max_depth = 1;
    film = render(Scene(lit));
    double floor = 0;
    for (size_t i = 0; i < film.rgba.size(); i += 4) floor += double(film.rgba[i]);
    EXPECT_NEAR(floor / double(film.rgba.size() / 4), 0.6 * 0.5 / kPiD * 3.0, 0.005);
}

}  // namespace
}  // namespace mstamp::render
