// Timing of the demo simulations at their shipped (demo) size: solving and writing every frame.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>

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

// One run each: a demo scenario takes tens of seconds; the figure to watch is < 120 s. The last
// two are the moving-collider scenarios: a hand scooping a pond, a shirt worn by the dancer.
const bool registered = [] {
    const std::pair<const char*, bool> scenarios[] = {{"cloth_wave", true},  {"cloth_drape", true},
                                                      {"water_bump", false}, {"water_collide", false},
                                                      {"hand_pond", false},  {"body_shirt", true}};
    for (const auto& [name, cloth] : scenarios)
        benchmark::RegisterBenchmark((std::string(cloth ? "BM_Cloth/" : "BM_Fluid/") + name).c_str(),
                                     [n = std::string(name), cloth](benchmark::State& state) {
                                         cloth ? BM_Cloth(state, n.c_str()) : BM_Fluid(state, n.c_str());
                                     })
            ->Iterations(1)
            ->Unit(benchmark::kSecond)
            ->UseRealTime();
    return true;
}();

}  // namespace

BENCHMARK_MAIN();
