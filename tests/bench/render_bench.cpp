// Renderer throughput against Embree alone on the same scene and rays, and the plane-and-sphere
// scene of DESIGN.md's reference command (compare with Embree's tutorial `pathtracer`, see
// tests/bench/render_vs_embree.sh).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "render/embree_scene.h"
#include "render/ray_log.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "tests/render/test_scenes.h"

namespace mstamp::render {
namespace {

// About a million triangles: a 708 × 708 rolling terrain (diffuse) and nine glossy spheres.
SceneDesc million_triangle_scene(int size, int samples) {
    SceneDesc s;
    s.materials = {test::lambert({0.55f, 0.5f, 0.4f}, "ground")};
    MaterialDesc glossy;
    glossy.name = "glossy";
    glossy.type = MaterialDesc::Type::MetallicRoughness;
    glossy.base_color = {0.9f, 0.7f, 0.3f};
    glossy.metallic = 1;
    glossy.roughness = 0.3f;
    s.materials.push_back(glossy);
    MeshDesc terrain = test::quad_mesh({-10, 0, 10}, {20, 0, 0}, {0, 0, -20}, 0, 708);
    terrain.normals.clear();
    for (glm::vec3& p : terrain.positions) p.y = 0.3f * std::sin(1.3f * p.x) * std::cos(0.9f * p.z) + 0.05f * std::sin(7.0f * p.x + 3.0f * p.z);
    s.meshes.push_back(std::move(terrain));
    for (int i = 0; i < 9; ++i)
        s.meshes.push_back(test::sphere_mesh({-4.0f + 4.0f * float(i % 3), 1.2f, -4.0f + 4.0f * float(i / 3)}, 1.0f, 48, 96, 1));
    SunDesc sun;
    sun.direction = {-1, -2, -1};
    sun.irradiance = 3;
    s.suns = {sun};
    s.environment.type = EnvironmentDesc::Type::Sky;
    s.camera.position = {0, 6, 12};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_degrees = 50;
    s.settings.width = s.settings.height = size;
    s.settings.samples = samples;
    s.settings.max_depth = 4;
    s.settings.rr_depth = 100;  // full-length paths, as the Embree-only loop
    return s;
}

// DESIGN.md's reference: `pathtracer --triangle-plane -10 -1 -10 20 0 0 0 0 20 100 100
// --triangle-sphere 0 0 0 1 256 --directionallight -1 -1 -1 2 2 2 --spp 1 --max-path-length 4
// --vp 0 1 -4 --vi 0 0 0 --size 512 512` (its camera has a 90° vertical field of view).
SceneDesc plane_and_sphere_scene() {
    SceneDesc s;
    s.materials = {test::lambert(glm::vec3(0.5f))};
    s.meshes.push_back(test::quad_mesh({-10, -1, -10}, {0, 0, 20}, {20, 0, 0}, 0, 100));
    // Embree's --triangle-sphere with 256 segments has 256 × 128 quads.
    s.meshes.push_back(test::sphere_mesh({0, 0, 0}, 1, 128, 256, 0));
    SunDesc sun;
    sun.direction = {-1, -1, -1};
    sun.irradiance = 2;
    sun.angular_diameter_degrees = 0;
    s.suns = {sun};
    s.camera.position = {0, 1, -4};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_degrees = 90;
    s.settings.width = s.settings.height = 512;
    s.settings.samples = 1;
    s.settings.max_depth = 4;
    s.settings.rr_depth = 100;
    return s;
}

const Scene& million_scene() {
    static const Scene scene(million_triangle_scene(256, 4));
    return scene;
}

void report(benchmark::State& state, uint64_t rays, uint64_t paths) {
    state.counters["Mrays/s"] = benchmark::Counter(double(rays) * 1e-6, benchmark::Counter::kIsRate);
    if (paths) state.counters["Mpaths/s"] = benchmark::Counter(double(paths) * 1e-6, benchmark::Counter::kIsRate);
}

void BM_Renderer_MillionTriangles(benchmark::State& state) {
    const Scene& scene = million_scene();
    uint64_t rays = 0, paths = 0;
    Film film;
    for (auto _ : state) {
        RenderStats stats;
        render(scene, film, &stats);
        benchmark::DoNotOptimize(film.rgba.data());
        rays += stats.rays;
        paths += stats.paths;
    }
    report(state, rays, paths);
}

uint32_t hash(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}
float to_unit(uint32_t h) { return float(h >> 8) * 0x1p-24f; }

// Embree alone: the same camera rays, then at every hit a shadow ray to the sun and a
// cosine-distributed bounce, up to the same depth; no shading, no materials, no sampler.
void BM_EmbreeOnly_MillionTriangles(benchmark::State& state) {
    const Scene& scene = million_scene();
    const EmbreeScene& rt = scene.rays();
    const RenderSettings& s = scene.settings();
    const vec3 to_sun = glm::normalize(vec3(1, 2, 1));
    uint64_t rays = 0, paths = 0;
    for (auto _ : state) {
        std::atomic<uint64_t> count{0};
        tbb::parallel_for(tbb::blocked_range<int>(0, s.height), [&](const tbb::blocked_range<int>& rows) {
            uint64_t local = 0;
            for (int y = rows.begin(); y != rows.end(); ++y)
                for (int x = 0; x < s.width; ++x)
                    for (int i = 0; i < s.samples; ++i) {
                        uint32_t h = hash(uint32_t((y * s.width + x) * s.samples + i));
                        const CameraRay cam = scene.camera().generate_ray(vec2(float(x) + to_unit(h), float(y) + to_unit(hash(h + 1))), vec2(0.5f));
                        Ray ray{cam.origin, cam.direction};
                        for (int depth = 0; depth <= s.max_depth; ++depth) {
                            RayHit hit;
                            ++local;
                            if (!rt.intersect(ray, hit) || depth == s.max_depth) break;
                            vec3 n = glm::normalize(hit.ng);
                            if (glm::dot(n, ray.direction) > 0) n = -n;
                            const vec3 p = ray.origin + hit.t * ray.direction + 1e-4f * n;
                            ++local;
                            benchmark::DoNotOptimize(rt.occluded(Ray{p, to_sun}));
                            h = hash(h + 2);
                            const vec3 d = sample_cosine_hemisphere(vec2(to_unit(h), to_unit(hash(h + 7))));
                            ray = Ray{p, ShadingFrame(n).to_world(d)};
                        }
                    }
            count += local;
        });
        rays += count.load();
        paths += uint64_t(s.width) * uint64_t(s.height) * uint64_t(s.samples);
    }
    report(state, rays, paths);
}

// Embree alone casting exactly the renderer's rays: one frame of BM_Renderer_MillionTriangles
// is recorded (EmbreeScene::set_ray_log), then replayed through the same calls the renderer
// makes (rtcIntersect1 for path rays, rtcOccluded1 for shadow rays), each thread's sequence
// whole and in order, in chunks over the same threads. Rays and Mrays/s count alike on both
// sides, so the two frame times compare directly (issue 18's ≥ 0.75× target).
void BM_EmbreeSameRays_MillionTriangles(benchmark::State& state) {
    const Scene& scene = million_scene();
    const EmbreeScene& rt = scene.rays();
    static const std::vector<RayLog::Entry> log = [&] {
        RayLog recorder;
        rt.set_ray_log(&recorder);
        Film film;
        render(scene, film, nullptr);
        rt.set_ray_log(nullptr);
        return recorder.rays();
    }();
    uint64_t rays = 0;
    constexpr size_t kChunk = 4096;
    for (auto _ : state) {
        std::atomic<uint64_t> hits{0};
        tbb::parallel_for(tbb::blocked_range<size_t>(0, (log.size() + kChunk - 1) / kChunk, 1),
                          [&](const tbb::blocked_range<size_t>& chunks) {
                              uint64_t local = 0;
                              for (size_t c = chunks.begin(); c != chunks.end(); ++c)
                                  for (size_t i = c * kChunk, end = std::min(log.size(), i + kChunk); i < end; ++i) {
                                      const RayLog::Entry& e = log[i];
                                      RayHit hit;
                                      local += e.shadow ? rt.occluded(e.ray) : rt.intersect(e.ray, hit);
                                  }
                              hits += local;
                          });
        benchmark::DoNotOptimize(hits.load());
        rays += log.size();
    }
    report(state, rays, 0);
}

// Ray sets for the intersect1 / packet / stream comparison: coherent primary rays in 4 × 2
// pixel blocks (packet order), and incoherent diffuse bounce rays from their hits.
struct RaySets {
    std::vector<Ray> primary, bounce;
};

const RaySets& ray_sets() {
    static const RaySets sets = [] {
        RaySets r;
        const Scene& scene = million_scene();
        const int w = scene.settings().width, h = scene.settings().height;
        for (int by = 0; by < h; by += 2)
            for (int bx = 0; bx < w; bx += 4)
                for (int k = 0; k < 8; ++k) {
                    const int x = bx + k % 4, y = by + k / 4;
                    const CameraRay c = scene.camera().generate_ray(vec2(float(x) + 0.5f, float(y) + 0.5f), vec2(0.5f));
                    r.primary.push_back(Ray{c.origin, c.direction});
                }
        uint32_t seed = 1;
        for (const Ray& pr : r.primary) {
            RayHit hit;
            if (!scene.rays().intersect(pr, hit)) continue;
            vec3 n = glm::normalize(hit.ng);
            if (glm::dot(n, pr.direction) > 0) n = -n;
            seed = hash(seed);
            const vec3 d = sample_cosine_hemisphere(vec2(to_unit(seed), to_unit(hash(seed + 3))));
            r.bounce.push_back(Ray{pr.origin + hit.t * pr.direction + 1e-4f * n, ShadingFrame(n).to_world(d)});
        }
        return r;
    }();
    return sets;
}

template <typename Cast>
void cast_in_parallel(benchmark::State& state, const std::vector<Ray>& rays, Cast cast) {
    std::vector<RayHit> hits(rays.size());
    for (auto _ : state) {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size() / 256), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t c = r.begin(); c != r.end(); ++c) cast(&rays[c * 256], &hits[c * 256], size_t(256));
        });
        benchmark::DoNotOptimize(hits.data());
    }
    report(state, uint64_t(state.iterations()) * (rays.size() / 256 * 256), 0);
}

const EmbreeScene& rt() { return million_scene().rays(); }

void BM_Primary_Intersect1(benchmark::State& state) {
    cast_in_parallel(state, ray_sets().primary, [](const Ray* r, RayHit* h, size_t n) {
        for (size_t i = 0; i < n; ++i) rt().intersect(r[i], h[i]);
    });
}
void BM_Primary_Packet8(benchmark::State& state) {
    cast_in_parallel(state, ray_sets().primary, [](const Ray* r, RayHit* h, size_t n) { rt().intersect_packets(r, h, n); });
}
void BM_Primary_StreamCoherent(benchmark::State& state) {
    cast_in_parallel(state, ray_sets().primary, [](const Ray* r, RayHit* h, size_t n) { rt().intersect_stream(r, h, n, true); });
}
void BM_Bounce_Intersect1(benchmark::State& state) {
    cast_in_parallel(state, ray_sets().bounce, [](const Ray* r, RayHit* h, size_t n) {
        for (size_t i = 0; i < n; ++i) rt().intersect(r[i], h[i]);
    });
}
void BM_Bounce_Packet8(benchmark::State& state) {
    cast_in_parallel(state, ray_sets().bounce, [](const Ray* r, RayHit* h, size_t n) { rt().intersect_packets(r, h, n); });
}
void BM_Bounce_StreamIncoherent(benchmark::State& state) {
    cast_in_parallel(state, ray_sets().bounce, [](const Ray* r, RayHit* h, size_t n) { rt().intersect_stream(r, h, n, false); });
}

// Arg 0: the plane-and-sphere scene; 1: the same with one small half-transparent quad out of
// the way (behind the camera, under the plane), which makes every shadow ray account for
// transparency (Scene::transmittance) although none ever meets it.
void BM_Renderer_PlaneAndSphere512(benchmark::State& state) {
    static const Scene plain(plane_and_sphere_scene());
    static const Scene with_transparency([] {
        SceneDesc s = plane_and_sphere_scene();
        MaterialDesc veil = test::lambert(glm::vec3(0.5f), "veil");
        veil.opacity = 0.5f;
        s.materials.push_back(veil);
        s.meshes.push_back(test::quad_mesh({0, -5, -10}, {0, 0, 1}, {1, 0, 0}, 1, 1));
        return s;
    }());
    const Scene& scene = state.range(0) ? with_transparency : plain;
    uint64_t rays = 0, paths = 0;
    Film film;
    for (auto _ : state) {
        RenderStats stats;
        render(scene, film, &stats);
        benchmark::DoNotOptimize(film.rgba.data());
        rays += stats.rays;
        paths += stats.paths;
    }
    report(state, rays, paths);
    state.counters["frames/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_Renderer_MillionTriangles)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_EmbreeOnly_MillionTriangles)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_EmbreeSameRays_MillionTriangles)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_Primary_Intersect1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Primary_Packet8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Primary_StreamCoherent)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Bounce_Intersect1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Bounce_Packet8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Bounce_StreamIncoherent)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Renderer_PlaneAndSphere512)->ArgName("transparent")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace mstamp::render

BENCHMARK_MAIN();
