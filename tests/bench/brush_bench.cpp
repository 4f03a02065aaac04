// Brush speed: posing the shipped (skinned) fish, with and without deformers, and pose-cache hits.
#include <benchmark/benchmark.h>

#include "core/io/gltf_pose.h"
#include "stamps/gltf_brush.h"
#include "stamps/pose_cache.h"

namespace {

const std::string kFish = std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/fish.glb";

// One full pose of the fish: keyframes, hierarchy, skinning of every vertex and normal, into
// a reused mesh (what a cache miss costs besides the allocation).
void BM_PoseFishInto(benchmark::State& state) {
    const mstamp::stamps::GltfBrush fish(kFish);
    mstamp::core::Mesh mesh;
    double t = 0;
    for (auto _ : state) {
        fish.poser().pose_into(0, t, mesh);
        benchmark::DoNotOptimize(mesh.positions.data());
        t += 0.013;
        if (t > 1.0) t -= 1.0;
    }
    state.counters["vertices"] = double(mesh.positions.size());
}
BENCHMARK(BM_PoseFishInto);

// Brush::pose through a key: a fresh mesh per call, as on a cache miss.
void BM_PoseFishBrush(benchmark::State& state) {
    const mstamp::stamps::GltfBrush fish(kFish);
    double t = 0;
    for (auto _ : state) {
        mstamp::core::Mesh m = fish.pose(fish.key(0, t));
        benchmark::DoNotOptimize(m.positions.data());
        t += 0.013;
        if (t > 1.0) t -= 1.0;
    }
}
BENCHMARK(BM_PoseFishBrush);

// The same with all four deformers on (stretch, taper, twist, bend): their cost on a miss.
void BM_PoseFishBrushDeformed(benchmark::State& state) {
    const mstamp::stamps::GltfBrush fish(kFish);
    const std::vector<double> values =
        fish.param_values({{"stretch", 1.2}, {"taper", -0.2}, {"twist", 0.3}, {"bend", 0.6}});
    double t = 0;
    for (auto _ : state) {
        mstamp::core::Mesh m = fish.pose(fish.key(0, t, {}, values));
        benchmark::DoNotOptimize(m.positions.data());
        t += 0.013;
        if (t > 1.0) t -= 1.0;
    }
}
BENCHMARK(BM_PoseFishBrushDeformed);

// A cache hit: key building excluded, lookup plus LRU touch plus shared_ptr copy included.
void BM_PoseCacheHit(benchmark::State& state) {
    const mstamp::stamps::GltfBrush fish(kFish);
    mstamp::stamps::PoseCache cache;
    std::vector<mstamp::stamps::PoseKey> keys;
    for (int i = 0; i < 48; ++i) keys.push_back(fish.key(0, i / 48.0));
    for (const auto& k : keys) cache.get(fish, k);  // warm: every pose of the clip cached
    size_t i = 0;
    for (auto _ : state) {
        auto mesh = cache.get(fish, keys[i]);
        benchmark::DoNotOptimize(mesh.get());
        i = (i + 1) % keys.size();
    }
}
BENCHMARK(BM_PoseCacheHit);

// Key building plus cache hit: what a stamp pays per frame when its pose is shared.
void BM_KeyAndCacheHit(benchmark::State& state) {
    const mstamp::stamps::GltfBrush fish(kFish);
    mstamp::stamps::PoseCache cache;
    for (int i = 0; i <= 48; ++i) cache.get(fish, fish.key(0, i / 48.0));
    double t = 0;
    for (auto _ : state) {
        auto mesh = cache.get(fish, fish.key(0, t));
        benchmark::DoNotOptimize(mesh.get());
        t += 1.0 / 48.0;
        if (t > 1.0) t -= 1.0;
    }
}
BENCHMARK(BM_KeyAndCacheHit);

}  // namespace

BENCHMARK_MAIN();
