// The rays a render traced, recorded for benchmarks (EmbreeScene::set_ray_log).
#pragma once

#include <tbb/enumerable_thread_specific.h>

#include <vector>

#include "render/embree_scene.h"

namespace mstamp::render {

/// Every ray an EmbreeScene traced while the log was set, per thread in the order traced:
/// closest-hit rays and shadow (occlusion) rays. `rays()` joins the threads' sequences, each
/// kept whole, so that a replay meets the rays in the renderer's order (a tile's paths
/// together), and with as much coherence.
struct RayLog {
    struct Entry {
        Ray ray;
        bool shadow = false;
    };
    void add(const Ray& ray, bool shadow) { m_per_thread.local().push_back({ray, shadow}); }
    std::vector<Entry> rays() const {
        std::vector<Entry> all;
        for (const std::vector<Entry>& part : m_per_thread) all.insert(all.end(), part.begin(), part.end());
        return all;
    }

private:
    tbb::enumerable_thread_specific<std::vector<Entry>> m_per_thread;
};

}  // namespace mstamp::render
