// Shot rendering building blocks: surfacing a 30,000-particle fluid frame, and per-frame
// assembly of 2,500 stamps over 40 poses against the render of that frame (640×360, 16 spp).
// Run: build/tests/bench/shot_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include "render/renderer.h"
#include "render/shot_frame.h"
#include "render/surfacing.h"
#include "stamps/gltf_brush.h"
#include "tests/render/test_scenes.h"

namespace mstamp::render {
namespace {

// A deterministic hash in [0, 1) for jitter.
float hash01(uint32_t i) {
    i ^= i >> 16;
    i *= 0x7feb352du;
    i ^= i >> 15;
    i *= 0x846ca68bu;
    i ^= i >> 16;
    return float(i >> 8) / float(1 << 24);
}

// A dam-break-like frame: a jittered block of 27,000 particles (spacing 0.02) and 3,000
// splash particles above it: 30,000 in all.
std::vector<glm::vec3> fluid_frame() {
    std::vector<glm::vec3> p;
    const float h = 0.02f;
    uint32_t k = 0;
    for (int i = 0; i < 45; ++i)
        for (int j = 0; j < 20; ++j)
            for (int l = 0; l < 30; ++l, ++k)
                p.push_back(glm::vec3(float(i) * h, float(j) * h, float(l) * h) +
                            0.3f * h * glm::vec3(hash01(3 * k), hash01(3 * k + 1), hash01(3 * k + 2)));
    for (uint32_t s = 0; s < 3000; ++s, ++k)
        p.push_back(glm::vec3(0.9f * hash01(3 * k), 0.45f + 0.3f * hash01(3 * k + 1), 0.6f * hash01(3 * k + 2)));
    return p;
}

void BM_SurfaceFluidFrame(benchmark::State& state) {
    const std::vector<glm::vec3> particles = fluid_frame();
    SurfacingSettings s;
    s.particle_radius = 0.03f;  // 1.5 × the spacing
    s.voxel_size = 0.015f;      // demo resolution: 2 voxels per radius
    s.smoothing_iterations = int(state.range(0));
    s.method = state.range(1) ? SurfacingSettings::Method::Smooth : SurfacingSettings::Method::Spheres;
    s.adaptivity = 0.2f;
    s.min_neighbours = int(state.range(2));
    SurfacingStats stats;
    for (auto _ : state) {
        const MeshDesc m = surface_particles(particles, s, 0, "fluid", &stats);
        benchmark::DoNotOptimize(m.triangles.data());
    }
    state.counters["particles"] = double(stats.particles);
    state.counters["triangles"] = double(stats.triangles);
    state.counters["voxels"] = double(stats.active_voxels);
    state.counters["spray"] = double(stats.spray);
}
// Arguments: Gaussian passes, the method (0 spheres, 1 Zhu-Bridson averaged spheres), and
// min_neighbours (particles with fewer neighbours are left out as spray; 0 keeps all).
BENCHMARK(BM_SurfaceFluidFrame)
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    ->Args({0, 1, 0})
    ->Args({0, 1, 3})
    ->Args({1, 1, 0})
    ->Args({1, 1, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// 2,500 fish in 40 phases of their swim clip over a ground plane, camera looking at them.
struct ShotFixture {
    stamps::GltfBrush fish{std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/fish.glb"};
    std::unique_ptr<ShotAssembler> shot;
    std::vector<StampPlacement> stamps;
    SceneDesc frame;

    ShotFixture() {
        SetDesc set;
        set.materials = {test::lambert(glm::vec3(0.4f, 0.45f, 0.5f), "ground")};
        set.meshes = {test::quad_mesh({-20, -1, 20}, {40, 0, 0}, {0, 0, -40}, 0, 8)};
        shot = std::make_unique<ShotAssembler>(std::vector<const stamps::Brush*>{&fish}, set,
                                               test::lambert(glm::vec3(0.8f), "default"));
        const double duration = fish.clips().at(0).duration_seconds;
        const float scale = 0.12f / std::max(fish.frame().radius, 1e-3f);
        for (int i = 0; i < 2500; ++i) {
            StampPlacement p;
            p.brush = 0;
            p.clip = 0;
            // 40 phases, exactly on the pose grid (one pose each).
            p.clip_time_seconds = std::round(duration * double(i % 40) / 40.0 * fish.pose_rate()) / fish.pose_rate();
            const float x = -3.0f + 6.0f * float(i % 50) / 49.0f, z = -3.0f + 4.0f * float(i / 50) / 49.0f;
            p.transform = glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), {x, 0.3f * std::sin(float(i)), z}),
                                                 0.7f * float(i), glm::vec3(0, 1, 0)),
                                     glm::vec3(scale));
            p.stamp_id = i;
            p.cluster_id = i / 10;
            stamps.push_back(p);
        }
        frame.camera.position = {0, 2.5f, 6};
        frame.camera.look_at = {0, 0, -1};
        frame.camera.fov_degrees = 45;
        frame.suns = {SunDesc{}};
        frame.environment.type = EnvironmentDesc::Type::Sky;
        frame.settings.width = 640;
        frame.settings.height = 360;
        frame.settings.samples = 16;
        frame.settings.max_depth = 4;
    }
};

ShotFixture& fixture() {
    static ShotFixture f;
    return f;
}

// Steady state: every pose is cached, the top level (2,500 instances) is rebuilt.
void BM_AssembleFrame2500Stamps(benchmark::State& state) {
    ShotFixture& f = fixture();
    ShotFrameStats st;
    f.shot->assemble(f.frame, f.stamps, "warm-up", &st);
    double reused = 0, used = 0;
    for (auto _ : state) {
        auto scene = f.shot->assemble(f.frame, f.stamps, "frame", &st);
        benchmark::DoNotOptimize(scene.get());
        reused += double(st.prototypes.reused);
        used += double(st.prototypes.reused + st.prototypes.built);
    }
    state.counters["instances"] = double(st.stamps);
    state.counters["poses"] = double(st.prototypes.built + st.prototypes.reused);
    state.counters["reuse"] = used > 0 ? reused / used : 0;
    state.counters["built"] = double(st.prototypes.built);
}
BENCHMARK(BM_AssembleFrame2500Stamps)->Unit(benchmark::kMillisecond)->UseRealTime();

// Cold start: a fresh cache builds the 40 poses (posing the glTF and building 40 BLASes).
void BM_AssembleFrameColdCache(benchmark::State& state) {
    ShotFixture& f = fixture();
    ShotFrameStats st;
    for (auto _ : state) {
        ShotAssembler shot({&f.fish}, {}, test::lambert(glm::vec3(0.8f), "default"));
        auto scene = shot.assemble(f.frame, f.stamps, "frame", &st);
        benchmark::DoNotOptimize(scene.get());
    }
    state.counters["built"] = double(st.prototypes.built);
}
BENCHMARK(BM_AssembleFrameColdCache)->Unit(benchmark::kMillisecond)->UseRealTime();

// The render of the assembled frame: 640×360, 16 samples per pixel.
void BM_RenderFrame2500Stamps(benchmark::State& state) {
    ShotFixture& f = fixture();
    auto scene = f.shot->assemble(f.frame, f.stamps, "frame");
    Film film;
    RenderStats rs;
    for (auto _ : state) render(*scene, film, &rs);
    state.counters["Mrays/s"] = double(rs.rays) / rs.seconds * 1e-6;
}
BENCHMARK(BM_RenderFrame2500Stamps)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace mstamp::render

BENCHMARK_MAIN();
