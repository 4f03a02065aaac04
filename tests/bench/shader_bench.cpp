// Motion-shader throughput: shade() calls per second for the shipped fish.lua over a
// Butterfly-Shirt-sized track set (2,578 clusters alive over 215 frames = 554,270 calls),
// the whole engine run (Lua calls and sorting the stamps into frames). Wall-clock time;
// the CPU column is the process's CPU time over all threads.
//
// BM_FishShaderCalls/THREADS/SCHOOLING: THREADS worker threads (0: all cores), SCHOOLING 0
// runs fish.lua with params.schooling = false (the figure of the goal of 3 M calls/s on 2
// threads), 1 with its default schooling over cluster:neighbours. These synthetic clusters
// are packed tight (about 25 neighbours within a schooling query, each queried again for its
// own neighbours), so schooling costs two orders of magnitude more per call; that variant
// shades 12 frames only (2,578 x 12 calls) to stay short.
#include <cmath>
#include <memory>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "core/atomic_file.h"
#include "core/tracks.h"
#include "stamps/brush_catalog.h"
#include "stamps/stamp_engine.h"

namespace {

using namespace mstamp;

constexpr int kClusters = 2578;
constexpr int kFrames = 215;

// Clusters swirling on circles at different heights and phases, every fifth one split from
// its neighbour, so fish turn, change speed and follow parents as in a real shot.
core::Tracks synthetic_tracks(int frames = kFrames) {
    core::Tracks tracks;
    tracks.fps = 24;
    tracks.first_frame = 1;
    tracks.last_frame = frames;
    for (int c = 0; c < kClusters; ++c) {
        core::ClusterTrack t;
        t.id = c;
        t.birth = 1;
        t.death = frames;
        if (c % 5 == 4) t.split_from = c - 1;
        const float phase = float(c) * 0.61f, r = 1.0f + float(c % 17) * 0.1f, w = 0.05f + float(c % 7) * 0.01f;
        for (int f = 1; f <= frames; ++f) {
            core::ClusterSample s;
            s.frame = f;
            const float a = phase + w * float(f);
            s.center = {r * std::cos(a), float(c % 11) * 0.1f + 0.002f * float(f), r * std::sin(a)};
            s.velocity = glm::vec3(-std::sin(a), 0.05f, std::cos(a)) * (r * w * 24.0f);
            s.point_velocity = s.velocity;
            s.cluster_velocity = s.velocity;
            s.radius = 0.08f + 0.01f * float(c % 5);
            s.count = 100;
            t.samples.push_back(s);
        }
        tracks.clusters.push_back(std::move(t));
    }
    return tracks;
}

/// Evaluates the layer's stamps once per iteration; returns the shader calls made in all.
size_t run_layer(benchmark::State& state, const stamps::ShaderLayer& layer) {
    size_t calls = 0;
    for (auto _ : state) {
        stamps::StampRunStats stats;
        stamps::StampSet set = stamps::evaluate_stamps({layer}, &stats);
        benchmark::DoNotOptimize(set.frames.data());
        calls += stats.shader_calls;
    }
    return calls;
}

// Arguments: worker threads (0: all cores), schooling (0: params.schooling = false, 1: on).
void BM_FishShaderCalls(benchmark::State& state) {
    std::unique_ptr<tbb::global_control> threads;
    if (state.range(0) > 0)
        threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                        size_t(state.range(0)));
    const bool schooling = state.range(1) != 0;
    const core::Tracks tracks = synthetic_tracks(schooling ? 12 : kFrames);
    stamps::InMemoryBrushCatalog brushes;
    brushes.add({"fish", 0.25, {0, 0, 1}, {0, 1, 0}, {{"swim", 1.0}}});
    const std::string path = std::string(MSTAMP_SOURCE_DIR) + "/scenes/shaders/fish.lua";
    const stamps::ShaderLayer layer{"fish", {path, core::read_file(path)}, &tracks, &brushes, {},
                                    {{"schooling", schooling}}};
    const size_t calls = run_layer(state, layer);
    state.counters["calls_per_s"] = benchmark::Counter(double(calls), benchmark::Counter::kIsRate);
    state.counters["calls_per_run"] = double(calls) / double(state.iterations());
}
BENCHMARK(BM_FishShaderCalls)
    ->ArgNames({"threads", "schooling"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// Cost of reading scene parameters: ten reads per shade() call through `params` (Arg 0: the
// proxy that records which names are read) or through a table whose metatable __index is the
// values table (Arg 1: how `params` was read before), on one thread.
void BM_ParamReads(benchmark::State& state) {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const core::Tracks tracks = synthetic_tracks();
    stamps::InMemoryBrushCatalog brushes;
    brushes.add({"fish", 0.25, {0, 0, 1}, {0, 1, 0}, {{"swim", 1.0}}});
    const std::string source = std::string(state.range(0) == 0 ? "local P = params\n"
                                                                : "local P = setmetatable({}, {__index = {size = 0.5}})\n") +
                               "function shade(cluster, stamp)\n  stamp.brush = 'fish'\n  local s = 0\n"
                               "  for i = 1, 10 do s = s + P.size end\n  stamp.scale = s\nend\n";
    const stamps::ShaderLayer layer{"fish", {"reads.lua", source}, &tracks, &brushes, {}, {{"size", 0.5}}};
    const size_t calls = run_layer(state, layer);
    state.counters["calls_per_s"] = benchmark::Counter(double(calls), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ParamReads)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
