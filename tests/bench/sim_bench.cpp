// Timing of the demo simulations at their shipped (demo) size: solving and writing every frame.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "tools/sim/sim_config.h"
#include "tools/sim/simulation.h"

namespace {

const std::string kSims = std::string(MSTAMP_SOURCE_DIR) + "/scenes/sims/";

/// A scratch output folder removed when the benchmark ends.
struct OutDir {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("mstamp_sim_bench_" + std::to_string(::getpid()));
    ~OutDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

template <typename Config, typename Run>
void run_scenario(benchmark::State& state, const Config& config, Run run) {
    OutDir out;
    mstamp::sim::RunSummary summary;
    for (auto _ : state) {
        mstamp::sim::RunOptions options;
        options.out_dir = out.path.string();
        summary = run(config, options);
    }
    state.counters["frames"] = summary.frames;
    state.counters["points"] = double(summary.max_points);
    state.counters["s_per_frame"] = summary.seconds / summary.frames;
}

void BM_Cloth(benchmark::State& state, const char* name) {
    const auto config = mstamp::sim::load_cloth_config(kSims + name + ".json");
    run_scenario(state, config, mstamp::sim::run_cloth);
}

void BM_Fluid(benchmark::State& state, const char* name) {
    const auto config = mstamp::sim::load_fluid_config(kSims + name + ".json");
    run_scenario(state, config, mstamp::sim::run_fluid);
}

// One run each: a demo scenario takes tens of seconds; the figure to watch is < 120 s.
BENCHMARK_CAPTURE(BM_Cloth, cloth_wave, "cloth_wave")
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Cloth, cloth_drape, "cloth_drape")
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Fluid, water_bump, "water_bump")
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Fluid, water_collide, "water_collide")
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
// The moving-collider scenarios: a hand scooping a pond, a shirt worn by the dancer.
BENCHMARK_CAPTURE(BM_Fluid, hand_pond, "hand_pond")
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Cloth, body_shirt, "body_shirt")
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
