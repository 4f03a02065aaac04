// The stamp engine: one ShaderRuntime per worker thread, clusters in parallel, results
// sorted into frames (also in parallel) in layer/cluster order, so that the output never
// depends on scheduling.
#include "stamps/stamp_engine.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>

#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "core/error.h"

namespace mstamp::stamps {

namespace {

// Resizes `v` to `n` elements, first asking the kernel for huge pages on a large buffer:
// filling a shot's stamps then costs a few dozen page faults instead of tens of thousands.
template <typename T>
void sized_for_bulk_fill(std::vector<T>* v, size_t n) {
    v->reserve(n);
    const size_t bytes = n * sizeof(T), page = 4096;
    if (bytes >= (size_t(8) << 20)) {
        const uintptr_t begin = (reinterpret_cast<uintptr_t>(v->data()) + page - 1) & ~(page - 1);
        const uintptr_t end = (reinterpret_cast<uintptr_t>(v->data()) + bytes) & ~(page - 1);
        if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
    }
    v->resize(n);
}

// Names of a layer's brushes and clips, interned in catalog order (sorted by name).
LayerNames layer_names(const ShaderLayer& layer, StampSet* set) {
    LayerNames names;
    names.layer = set->intern(layer.name);
    for (const std::string& name : layer.brushes->names()) {
        const BrushInfo* brush = layer.brushes->find(name);
        MSTAMP_CHECK(brush != nullptr);
        names.brushes[brush] = set->intern(brush->name);
        for (const ClipInfo& clip : brush->clips) names.clips[&clip] = set->intern(clip.name);
    }
    return names;
}

// Evaluates one layer into per-cluster stamp lists; throws the first cluster's error.
// `params_read` receives which params the script read over every cluster (and its top level).
std::vector<ClusterStamps> evaluate_layer(const ShaderLayer& layer, const LayerNames& names, int first_id,
                                          tbb::enumerable_thread_specific<StampArena>& arenas, size_t* calls,
                                          std::vector<bool>* params_read) {
    // Compile and run the top level once here: syntax errors and a missing shade() are
    // reported before any thread starts.
    const ShaderRuntime check(layer);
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
                runtime->shade_cluster(i, first_id + int(i), names, &arenas.local(), &results[i]);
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
    // Every cluster ran, so the union of the runtimes' reads does not depend on which thread
    // shaded which cluster.
    *params_read = check.params_read();
    for (const auto& r : runtimes) {
        if (!r) continue;
        *calls += r->call_count();
        for (size_t p = 0; p < params_read->size(); ++p)
            if (r->params_read()[p]) (*params_read)[p] = true;
    }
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
    std::vector<LayerNames> names;
    for (const ShaderLayer& layer : layers) names.push_back(layer_names(layer, &set));

    size_t calls = 0;
    tbb::enumerable_thread_specific<StampArena> arenas;  // the records, until sorted into frames
    std::vector<ClusterStamps> clusters;                 // every layer's clusters, in layer order
    std::vector<std::vector<std::string>> unread(layers.size());
    int next_id = 0;
    // Every layer sees every other layer's clusters (cluster:neighbours_in): all tracks are
    // known before any shader runs, so no order between shader calls is needed.
    std::vector<std::pair<std::string, const core::Tracks*>> peers;
    for (const ShaderLayer& layer : layers) peers.push_back({layer.name, layer.tracks});
    for (size_t l = 0; l < layers.size(); ++l) {
        std::vector<bool> read;
        ShaderLayer layer = layers[l];
        if (layer.peers.empty()) layer.peers = peers;
        std::vector<ClusterStamps> r =
            evaluate_layer(layer, names[l], next_id, arenas, &calls, &read);
        if (!r.empty())
            for (size_t p = 0; p < read.size(); ++p)
                if (!read[p]) unread[l].push_back(layers[l].params[p].name);
        next_id += int(r.size());
        for (ClusterStamps& c : r) clusters.push_back(std::move(c));
    }
    if (stats) {
        stats->shader_calls = calls;
        stats->unread_params = std::move(unread);
    }

    // Head and tail frames of tracks without a frame range may reach outside [lo, hi].
    for (const ClusterStamps& c : clusters)
        if (!c.stamps.empty()) {
            lo = std::min(lo, c.stamps.front().first);
            hi = std::max(hi, c.stamps.back().first);
        }
    if (lo > hi) return set;

    // Param names, interned in order of first use (cluster order, then frame order; a
    // cluster's params before its morph targets); per cluster, its names' ids.
    std::vector<std::vector<NameId>> param_ids(clusters.size()), morph_ids(clusters.size());
    for (size_t i = 0; i < clusters.size(); ++i) {
        for (const std::string& name : clusters[i].param_names) param_ids[i].push_back(set.intern(name));
        for (const std::string& name : clusters[i].morph_names) morph_ids[i].push_back(set.intern(name));
    }

    std::vector<size_t> counts(size_t(hi - lo + 1), 0), param_counts(counts.size(), 0),
        morph_counts(counts.size(), 0);
    for (const ClusterStamps& c : clusters)
        for (const auto& [frame, s] : c.stamps) {
            ++counts[size_t(frame - lo)];
            param_counts[size_t(frame - lo)] += s.params_count;
            morph_counts[size_t(frame - lo)] += s.morph_count;
        }
    set.frames.resize(counts.size());
    std::vector<size_t> param_first(counts.size(), 0), morph_first(counts.size(), 0);
    size_t total = 0, total_params = 0, total_morphs = 0;
    for (size_t i = 0; i < counts.size(); ++i) {
        set.frames[i] = {lo + int(i), uint32_t(total), uint32_t(counts[i])};
        param_first[i] = total_params;
        morph_first[i] = total_morphs;
        total += counts[i];
        total_params += param_counts[i];
        total_morphs += morph_counts[i];
    }
    MSTAMP_CHECK(total <= std::numeric_limits<uint32_t>::max() && total_params <= std::numeric_limits<uint32_t>::max() &&
                 total_morphs <= std::numeric_limits<uint32_t>::max());
    sized_for_bulk_fill(&set.stamps, total);
    sized_for_bulk_fill(&set.params, total_params);
    sized_for_bulk_fill(&set.morphs, total_morphs);
    tbb::parallel_for(size_t(0), set.frames.size(), [&](size_t i) {
        const StampFrame& frame = set.frames[i];
        size_t out = frame.first, out_param = param_first[i], out_morph = morph_first[i];
        for (size_t ci = 0; ci < clusters.size(); ++ci) {
            const ClusterStamps& c = clusters[ci];
            if (c.stamps.empty() || c.stamps.front().first > frame.frame || c.stamps.back().first < frame.frame) continue;
            // Frames are increasing within a cluster; an invisible frame leaves a gap.
            const size_t guess = size_t(frame.frame - c.stamps.front().first);
            size_t k = guess < c.stamps.size() && c.stamps[guess].first == frame.frame
                           ? guess
                           : size_t(std::lower_bound(c.stamps.begin(), c.stamps.end(), frame.frame,
                                                     [](const auto& e, int f) { return e.first < f; }) -
                                    c.stamps.begin());
            if (k >= c.stamps.size() || c.stamps[k].first != frame.frame) continue;
            StampInstance s = c.stamps[k].second;
            const size_t begin = out_param;
            for (uint32_t p = 0; p < s.params_count; ++p) {
                const auto& [name, value] = c.params[s.params_begin + p];
                set.params[out_param++] = {param_ids[ci][name], value};
            }
            s.params_begin = uint32_t(begin);
            const size_t morph_begin = out_morph;
            for (uint32_t m = 0; m < s.morph_count; ++m) {
                const auto& [name, value] = c.morphs[s.morph_begin + m];
                set.morphs[out_morph++] = {morph_ids[ci][name], value};
            }
            s.morph_begin = uint32_t(morph_begin);
            set.stamps[out++] = s;
        }
    });
    return set;
}

}  // namespace mstamp::stamps
