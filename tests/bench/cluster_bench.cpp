// Clustering speed at the paper's Table 1 sizes, on flowing synthetic data made in memory.
//
// A river slab flows along x with a travelling wobble in y and z; points leaving the far end
// vanish and as many appear at the near end, so clusters are born and die all along. Only
// SpaceTimeClustering::add_frame and finish are timed: generating each frame is not.
//
// To check that a faster version gives the same result, set MSTAMP_BENCH_DUMP=PREFIX: each
// whole-run benchmark writes its tracks to PREFIX.NAME.json and the FNV-1a hash of every
// frame's labels to PREFIX.NAME.labels (compare two builds with cmp). MSTAMP_BENCH_THREADS=N
// caps the worker threads (the result must not depend on it).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <glm/geometric.hpp>
#include <memory>
#include <string>
#include <vector>

#include "core/cluster/centre_grid.h"
#include "core/features.h"
#include "core/frame.h"
#include "core/cluster/spatial_clustering.h"
#include "core/cluster/tracking.h"
#include "core/io/tracks_io.h"

namespace {

using namespace mstamp;

struct River {
    size_t points;
    int frames;
    double length, width, depth;  // slab size, scene units
    double radius;                // cluster radius giving about the paper's cluster count
    double flow_per_frame;        // x advance per frame

    static double unit(uint64_t a, uint64_t b) {
        uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull);
        x ^= x >> 31;
        x *= 0xBF58476D1CE4E5B9ull;
        x ^= x >> 27;
        x *= 0x94D049BB133111EBull;
        x ^= x >> 33;
        return double(x >> 11) * (1.0 / 9007199254740992.0);
    }

    /// Frame f: every point's position and velocity (units/s at `fps`).
    void frame(int f, double fps, core::Frame& out, core::FeatureTable& features) const {
        out.frame = f;
        out.positions.resize(points);
        out.velocities.resize(points);
        features.frame = f;
        features.point_count = points;
        features.columns.resize(1);
        features.columns[0].name = "speed";
        features.columns[0].values.resize(points);
        const double k = 2.0 * M_PI / (length / 3.0), w = 0.08, amp = 0.3 * width / 6.0;
        for (size_t i = 0; i < points; ++i) {
            const double x0 = unit(i, 0) * length, y0 = unit(i, 1) * width, z0 = unit(i, 2) * depth;
            // Faster in the middle of the river than at its banks.
            const double u = flow_per_frame * (0.6 + 0.8 * std::sin(M_PI * y0 / width));
            const double x = std::fmod(x0 + u * f, length);
            const double phase = k * x + w * f;
            const double y = y0 + amp * std::sin(phase);
            const double z = z0 + 0.5 * amp * std::cos(0.7 * phase + y0);
            const double vx = u, vy = amp * std::cos(phase) * (k * u + w),
                         vz = -0.5 * amp * std::sin(0.7 * phase + y0) * 0.7 * (k * u + w);
            out.positions[i] = glm::vec3(float(x), float(y), float(z));
            out.velocities[i] = glm::vec3(float(vx * fps), float(vy * fps), float(vz * fps));
            features.columns[0].values[i] = float(std::sqrt(vx * vx + vy * vy + vz * vz) * fps);
        }
    }
};

// Table 1 "Water Fish": 134,651 points x 127 frames, 238 clusters, 6 s in the paper.
const River kWaterFish{134651, 127, 24.0, 6.0, 1.5, 1.0, 0.06};
// Table 1 "Butterfly Shirt": 457,748 points x 215 frames, 2,578 clusters, 38 s in the paper.
const River kButterflyShirt{457748, 215, 48.0, 12.0, 1.0, 0.6, 0.06};

double process_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// Writes a run's tracks and label hash when MSTAMP_BENCH_DUMP is set.
void dump_result(const char* name, const core::Tracks& tracks, uint64_t label_hash) {
    const char* prefix = std::getenv("MSTAMP_BENCH_DUMP");
    if (!prefix || !*prefix) return;
    const std::string base = std::string(prefix) + "." + name;
    core::write_tracks(base + ".json", tracks);
    if (FILE* f = std::fopen((base + ".labels").c_str(), "w")) {
        std::fprintf(f, "%016llx\n", static_cast<unsigned long long>(label_hash));
        std::fclose(f);
    }
}

void run_river(benchmark::State& state, const River& river, const char* name) {
    const double fps = 24;
    core::ClusterParams params;
    params.radius = river.radius;
    params.tolerance = 0.3;
    params.max_velocity = 3.0 * river.flow_per_frame * fps;
    params.velocity = core::VelocityMode::Points;
    core::Frame frame;
    core::FeatureTable features;
    size_t clusters = 0, births = 0, splits = 0, merges = 0, unclustered = 0, alive = 0;
    uint64_t label_hash = 0;  // FNV-1a of every frame's labels: equal results, equal hash
    double first_frame_seconds = 0.0, total_seconds = 0.0, cpu_seconds = 0.0;
    double cluster_cpu_seconds = 0.0;
    for (auto _ : state) {
        double seconds = 0.0;
        unclustered = 0;
        label_hash = 1469598103934665603ull;
        const auto cpu0 = std::clock();
        double cluster_cpu = 0.0;  // process CPU (all threads) of the timed calls alone
        core::SpaceTimeClustering st(params, fps);
        for (int f = 1; f <= river.frames; ++f) {
            river.frame(f, fps, frame, features);
            const double c0 = process_cpu_seconds();
            const auto t0 = std::chrono::steady_clock::now();
            const std::vector<int32_t> labels = st.add_frame(frame, {}, features);
            seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            cluster_cpu += process_cpu_seconds() - c0;
            for (int32_t l : labels) {
                unclustered += l < 0;
                label_hash = (label_hash ^ uint32_t(l)) * 1099511628211ull;
            }
            if (f == 1) first_frame_seconds = seconds;
        }
        const double c0 = process_cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        const core::Tracks tracks = st.finish();
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        cluster_cpu += process_cpu_seconds() - c0;
        cluster_cpu_seconds = cluster_cpu;
        state.SetIterationTime(seconds);
        total_seconds = seconds;
        cpu_seconds = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
        clusters = tracks.clusters.size();
        births = splits = merges = alive = 0;
        for (const core::ClusterTrack& t : tracks.clusters) {
            births += t.birth > 1;
            alive += t.samples.size();
            splits += t.split_from.has_value();
            merges += t.merge_into.has_value();
        }
        dump_result(name, tracks, label_hash);
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    state.counters["clusters"] = double(clusters);
    state.counters["births"] = double(births);
    state.counters["splits"] = double(splits);
    state.counters["merges"] = double(merges);
    state.counters["unclustered_pct"] =
        100.0 * double(unclustered) / double(river.points * size_t(river.frames));
    state.counters["alive_per_frame"] = double(alive) / river.frames;
    state.counters["first_frame_s"] = first_frame_seconds;
    state.counters["tracking_s"] = total_seconds - first_frame_seconds;
    state.counters["process_cpu_incl_input_s"] = cpu_seconds;
    state.counters["cluster_cpu_s"] = cluster_cpu_seconds;
    state.counters["label_hash_lo32"] = double(label_hash & 0xffffffffu);
    state.counters["peak_rss_MB"] = double(usage.ru_maxrss) / 1024.0;
}

void BM_ClusterWaterFish(benchmark::State& state) { run_river(state, kWaterFish, "water_fish"); }
void BM_ClusterButterflyShirt(benchmark::State& state) {
    run_river(state, kButterflyShirt, "butterfly_shirt");
}

// The first frame alone: spatial clustering of every point.
// `tile_points` as in cluster_spatially (SIZE_MAX: one greedy order over the whole region).
void spatial_first_frame(benchmark::State& state, const River& river,
                         size_t tile_points = core::kSpatialTilePoints) {
    core::Frame frame;
    core::FeatureTable features;
    river.frame(1, 24, frame, features);
    core::ClusterParams params;
    params.radius = river.radius;
    std::vector<uint32_t> all(frame.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = uint32_t(i);
    core::PointClusters result;
    const double c0 = process_cpu_seconds();
    for (auto _ : state)
        result = core::cluster_spatially(frame.positions, all, params, tile_points);
    state.counters["cpu_per_iter_s"] =
        (process_cpu_seconds() - c0) / double(std::max<int64_t>(1, state.iterations()));
    // Quality: clusters, points left out, mean radius recomputed from the members.
    double radius_sum = 0.0;
    size_t clustered = 0;
    for (size_t c = 0; c < result.size(); ++c) {
        glm::dvec3 centre(0.0);
        for (const uint32_t* p = result.begin(c); p != result.end(c); ++p)
            centre += glm::dvec3(frame.positions[*p]);
        centre /= double(result.count(c));
        double r = 0.0;
        for (const uint32_t* p = result.begin(c); p != result.end(c); ++p)
            r = std::max(r, glm::length(glm::dvec3(frame.positions[*p]) - centre));
        radius_sum += r;
        clustered += result.count(c);
    }
    state.counters["clusters"] = double(result.size());
    state.counters["unclustered_pct"] = 100.0 * double(all.size() - clustered) / double(all.size());
    state.counters["mean_radius"] = result.size() ? radius_sum / double(result.size()) : 0.0;
}

// Generating the input alone (subtract from a run's process CPU to get clustering CPU).
void generate_only(benchmark::State& state, const River& river) {
    core::Frame frame;
    core::FeatureTable features;
    for (auto _ : state)
        for (int f = 1; f <= river.frames; ++f) {
            river.frame(f, 24, frame, features);
            benchmark::DoNotOptimize(frame.positions.data());
        }
}
void BM_InputWaterFish(benchmark::State& state) { generate_only(state, kWaterFish); }
void BM_InputButterflyShirt(benchmark::State& state) { generate_only(state, kButterflyShirt); }

BENCHMARK(BM_InputWaterFish)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_InputButterflyShirt)->Unit(benchmark::kSecond)->Iterations(1);
void BM_SpatialWaterFishFrame(benchmark::State& state) { spatial_first_frame(state, kWaterFish); }
void BM_SpatialButterflyShirtFrame(benchmark::State& state) {
    spatial_first_frame(state, kButterflyShirt);
}

// One frame's grid of predicted centres at the Butterfly Shirt size (about 1,744 live
// clusters of radius 0.6 in the 48 x 12 x 1 slab), rebuilt every frame by the tracking in
// the same buffers (as here: the first iteration allocates them).
void BM_CentreGridButterflyShirt(benchmark::State& state) {
    const River& river = kButterflyShirt;
    std::vector<glm::dvec3> centres(1744);
    for (size_t i = 0; i < centres.size(); ++i)
        centres[i] = {River::unit(i, 7) * river.length, River::unit(i, 8) * river.width,
                      River::unit(i, 9) * river.depth};
    const double reach = river.radius * 1.3;
    core::CentreGrid grid;
    for (auto _ : state) {
        grid.rebuild(centres, reach);
        benchmark::DoNotOptimize(&grid);
    }
}
BENCHMARK(BM_CentreGridButterflyShirt)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SpatialWaterFishFrameUntiled(benchmark::State& state) {
    spatial_first_frame(state, kWaterFish, SIZE_MAX);
}
void BM_SpatialButterflyShirtFrameUntiled(benchmark::State& state) {
    spatial_first_frame(state, kButterflyShirt, SIZE_MAX);
}

BENCHMARK(BM_SpatialWaterFishFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpatialButterflyShirtFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpatialWaterFishFrameUntiled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpatialButterflyShirtFrameUntiled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClusterWaterFish)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_ClusterButterflyShirt)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
    std::unique_ptr<tbb::global_control> threads;
    if (const char* n = std::getenv("MSTAMP_BENCH_THREADS"); n && std::atoi(n) > 0)
        threads = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, size_t(std::atoi(n)));
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
