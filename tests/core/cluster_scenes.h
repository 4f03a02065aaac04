// Synthetic animations for the clustering tests: blobs, segments and sheets made in memory.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <glm/geometric.hpp>
#include <vector>

#include "core/features.h"
#include "core/frame.h"
#include "core/cluster/tracking.h"
#include "core/tracks.h"
#include "tests/hash01.h"

namespace mstamp::test {

/// `n` offsets uniformly inside a ball of radius `r` (rejection sampling), fixed by `seed`.
inline std::vector<glm::vec3> ball_offsets(int n, double r, uint64_t seed) {
    std::vector<glm::vec3> out;
    for (uint64_t k = 0; out.size() < size_t(n); ++k) {
        const glm::dvec3 p(2 * hash01(seed, 3 * k) - 1, 2 * hash01(seed, 3 * k + 1) - 1,
                           2 * hash01(seed, 3 * k + 2) - 1);
        if (glm::dot(p, p) <= 1.0) out.push_back(glm::vec3(p * r));
    }
    return out;
}

/// A group of points moving rigidly: offsets around a centre that moves with `center(frame)`.
struct Group {
    std::vector<glm::vec3> offsets;
    std::function<glm::dvec3(int)> center;
    int first = -1000000, last = 1000000;  ///< frames where the group exists
};

/// The frame `f` of a scene made of groups; velocities by central differences of the centres.
inline core::Frame scene_frame(const std::vector<Group>& groups, int f, double fps) {
    core::Frame frame;
    frame.frame = f;
    for (const Group& g : groups) {
        if (f < g.first || f > g.last) continue;
        const glm::dvec3 c = g.center(f);
        const glm::dvec3 v = (g.center(f + 1) - g.center(f - 1)) * (0.5 * fps);
        for (const glm::vec3& o : g.offsets) {
            frame.positions.push_back(glm::vec3(c + glm::dvec3(o)));
            frame.velocities.push_back(glm::vec3(v));
        }
    }
    return frame;
}

/// The result of clustering a synthetic sequence: tracks and per-frame labels.
struct Run {
    core::Tracks tracks;
    std::vector<core::Frame> frames;
    std::vector<std::vector<int32_t>> labels;
};

/// Clusters frames [first, last] from `make(frame)` with every point selected and no features.
inline Run run_clustering(const std::function<core::Frame(int)>& make, int first, int last,
                          const core::ClusterParams& params, double fps) {
    Run run;
    core::SpaceTimeClustering st(params, fps);
    for (int f = first; f <= last; ++f) {
        core::Frame frame = make(f);
        core::FeatureTable features;
        features.frame = f;
        features.point_count = frame.size();
        run.labels.push_back(st.add_frame(frame, {}, features));
        run.frames.push_back(std::move(frame));
    }
    run.tracks = st.finish();
    return run;
}

}  // namespace mstamp::test
