// Selection speed on a 500k-point frame: rule evaluation alone, and with the columns it reads.
#include <benchmark/benchmark.h>

#include <random>

#include "core/features.h"
#include "core/selection.h"

namespace mstamp::core {
namespace {

constexpr size_t kPoints = 500000;

/// A particle frame with random positions, velocities, ids and one attribute.
Frame particle_frame(size_t n) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    Frame f;
    f.frame = 40;
    f.positions.resize(n);
    f.velocities.resize(n);
    f.ids.resize(n);
    std::vector<float> temperature(n);
    for (size_t i = 0; i < n; ++i) {
        f.positions[i] = {u(rng), u(rng), u(rng)};
        f.velocities[i] = {2.0f * u(rng), 2.0f * u(rng), 2.0f * u(rng)};
        f.ids[i] = int64_t(i);
        temperature[i] = 300.0f + 50.0f * u(rng);
    }
    f.set_attribute("temperature", std::move(temperature));
    return f;
}

const char* const kSceneRule =
    R"({"all": [{"feature": "P.y", "gt": 0.4}, {"feature": "frame", "ge": 10}]})";
const char* const kNestedRule = R"({"all": [{"feature": "P.y", "in": [-0.5, 0.8]},
    {"any": [{"feature": "speed", "gt": 1.5}, {"feature": "temperature", "lt": 280}]},
    {"not": {"feature": "P.x", "lt": -0.9}}, {"feature": "age", "le": 30}]})";

void run_rule(benchmark::State& state, const Rule& rule) {
    Frame frame = particle_frame(kPoints);
    FeatureExtractor fx(24.0, rule_features(rule));
    const FeatureTable table = fx.extract(frame);
    size_t selected = 0;
    for (auto _ : state) {
        std::vector<uint8_t> mask = evaluate_rule(rule, table);
        benchmark::DoNotOptimize(mask.data());
        selected = selected_count(mask);
    }
    state.counters["selected"] = double(selected);
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPoints));
}

void BM_EvaluateSceneRule(benchmark::State& state) {
    run_rule(state, parse_rule_json(kSceneRule, "bench"));
}
void BM_EvaluateNestedRule(benchmark::State& state) {
    run_rule(state, parse_rule_json(kNestedRule, "bench"));
}
void BM_EvaluateCompactRule(benchmark::State& state) {
    run_rule(state, parse_rule("P.y>0.4,speed<=2"));
}

/// Extracting the columns the rule reads, then evaluating it: the whole per-frame cost.
void BM_ExtractAndEvaluateNestedRule(benchmark::State& state) {
    const Frame frame = particle_frame(kPoints);
    const Rule rule = parse_rule_json(kNestedRule, "bench");
    FeatureExtractor fx(24.0, rule_features(rule));
    int frame_number = frame.frame;
    Frame f = frame;
    for (auto _ : state) {
        f.frame = frame_number++;  // frames are fed in order, as a sequence streams them
        const FeatureTable table = fx.extract(f);
        std::vector<uint8_t> mask = evaluate_rule(rule, table);
        benchmark::DoNotOptimize(mask.data());
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPoints));
}

BENCHMARK(BM_EvaluateSceneRule)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EvaluateNestedRule)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EvaluateCompactRule)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExtractAndEvaluateNestedRule)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mstamp::core
