// The stamp engine: one ShaderRuntime per worker thread, clusters in parallel, results
// merged in cluster order so that the output never depends on scheduling.
#include "stamps/stamp_engine.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "core/error.h"

namespace mstamp::stamps {

namespace {

using ClusterStamps = std::vector<std::pair<int, StampInstance>>;

// Evaluates one layer into per-cluster stamp lists; throws the first cluster's error.
std::vector<ClusterStamps> evaluate_layer(const ShaderLayer& layer, int first_id, size_t* calls) {
    // Compile and run the top level once here: syntax errors and a missing shade() are
    // reported before any thread starts.
    { ShaderRuntime check(layer); }
    const size_t n = layer.tracks->clusters.size();
    std::vector<ClusterStamps> results(n);
    std::vector<std::optional<Error>> errors(n);
    std::atomic<size_t> first_error{std::numeric_limits<size_t>::max()};
    tbb::enumerable_thread_specific<std::unique_ptr<ShaderRuntime>> runtimes;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4), [&](const tbb::blocked_range<size_t>& range) {
        std::unique_ptr<ShaderRuntime>& runtime = runtimes.local();
        for (size_t i = range.begin(); i != range.end(); ++i) {
            // Clusters after a failed one need not run: only the first error is reported,
            // and every cluster before it still runs, so that error is always the same one.
            if (i > first_error.load(std::memory_order_relaxed)) return;
            try {
                if (!runtime) runtime = std::make_unique<ShaderRuntime>(layer);
                runtime->shade_cluster(i, first_id + int(i), &results[i]);
            } catch (const Error& e) {
                errors[i] = e;
                size_t cur = first_error.load();
                while (i < cur && !first_error.compare_exchange_weak(cur, i)) {
                }
                return;
            }
        }
    });
    if (first_error.load() != std::numeric_limits<size_t>::max()) throw *errors[first_error.load()];
    for (const auto& r : runtimes)
        if (r) *calls += r->call_count();
    return results;
}

}  // namespace

StampSet evaluate_stamps(const std::vector<ShaderLayer>& layers, StampRunStats* stats) {
    StampSet set;
    if (layers.empty()) return set;
    set.fps = layers.front().tracks->fps;
    int lo = std::numeric_limits<int>::max(), hi = std::numeric_limits<int>::min();
    for (const ShaderLayer& layer : layers) {
        MSTAMP_CHECK(layer.tracks && layer.brushes);
        if (std::fabs(layer.tracks->fps - set.fps) > 1e-9)
            throw Error("layer " + layer.name, "tracks run at " + std::to_string(layer.tracks->fps) +
                                                   " fps, other layers at " + std::to_string(set.fps));
        if (layer.tracks->last_frame >= layer.tracks->first_frame) {
            lo = std::min(lo, layer.tracks->first_frame);
            hi = std::max(hi, layer.tracks->last_frame);
        }
        for (const core::ClusterTrack& c : layer.tracks->clusters) {
            lo = std::min(lo, c.birth);
            hi = std::max(hi, c.death);
        }
    }
    size_t calls = 0;
    std::vector<std::vector<ClusterStamps>> per_layer;
    int next_id = 0;
    for (const ShaderLayer& layer : layers) {
        per_layer.push_back(evaluate_layer(layer, next_id, &calls));
        next_id += int(layer.tracks->clusters.size());
    }
    // Head and tail frames of a layer without a frame range may reach outside [lo, hi].
    for (const auto& clusters : per_layer)
        for (const ClusterStamps& c : clusters)
            if (!c.empty()) {
                lo = std::min(lo, c.front().first);
                hi = std::max(hi, c.back().first);
            }
    if (lo > hi) return set;
    set.frames.resize(size_t(hi - lo + 1));
    for (int f = lo; f <= hi; ++f) set.frames[size_t(f - lo)].frame = f;
    for (auto& clusters : per_layer)
        for (ClusterStamps& c : clusters)
            for (auto& [frame, inst] : c) set.frames[size_t(frame - lo)].stamps.push_back(std::move(inst));
    if (stats) stats->shader_calls = calls;
    return set;
}

}  // namespace mstamp::stamps
