// Spatial clustering of one frame: radius-bounded agglomeration (paper §4.1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "core/tracks.h"

namespace mstamp::core {

/// Clusters as lists of point indices: cluster c holds members[offsets[c] .. offsets[c+1]),
/// each list in increasing point index.
struct PointClusters {
    std::vector<uint32_t> members;
    std::vector<uint32_t> offsets{0};

    size_t size() const { return offsets.size() - 1; }
    size_t count(size_t c) const { return offsets[c + 1] - offsets[c]; }
    const uint32_t* begin(size_t c) const { return members.data() + offsets[c]; }
    const uint32_t* end(size_t c) const { return members.data() + offsets[c + 1]; }
};

/// Regions holding more points than this are clustered as tiles (see cluster_spatially).
/// Measured on the Butterfly Shirt first frame: 8,192 costs 0.93× the CPU of 32,768 and
/// 65,536 1.1×, but smaller tiles shift the result further from the untiled greedy order
/// (Water Fish: 143 clusters at 8,192, 171 at 32,768, 172 untiled).
inline constexpr size_t kSpatialTilePoints = 32768;

/// Agglomerative clustering of `positions[indices]`: every point starts as a cluster of
/// radius 0; the active pair with the smallest merged radius merges until the closest pair
/// cannot merge without exceeding `params.max_radius()`; then each of the two with radius at
/// least `params.min_radius()` (and `params.min_points` members) is emitted, while a smaller
/// one stays active as long as a neighbour can still take it. Points left in clusters that
/// never reach `min_radius` stay unclustered.
///
/// Guarantees: every returned cluster's radius (largest distance from its mean to a member)
/// lies in [min_radius, max_radius]; every point is in at most one cluster. Neighbours come
/// from a k-nearest-neighbour graph built on a uniform grid (never all pairs); the merge order
/// uses the bounding-sphere radius of the merged pair (exact for two points, an upper bound
/// otherwise) while the decision to merge uses the exact radius.
///
/// Regions (connected at 2·max_radius) are clustered in parallel. A region of at most
/// `tile_points` points follows the greedy order above exactly. A larger one is cut by
/// recursive bisection at the median (by coordinate, then index) of its longest bounding-box
/// axis into tiles of at most `tile_points` points, each clustered greedily on its own points
/// alone (in parallel; every cluster a tile emits is final; a tile numbers its points in
/// Morton order for memory locality, which decides only ties between equal merge keys). This
/// is a variant of the greedy order, not the same result: on the Table 1 benchmarks it gives
/// within 1% as many clusters of a mean radius within 0.5% (cluster_bench
/// BM_Spatial*FrameUntiled is the plain order for comparison). The points all tiles leave
/// unclustered are then clustered once more, untiled (regions again, greedy order), so that
/// clusters can straddle tile borders there. The result does not depend on the thread count:
/// clusters are ordered by region (regions by their smallest index), a tiled region's by tile
/// in bisection order (lower half first), and by emission order inside a region or tile; the
/// second pass's clusters come after all of these, in the same order among themselves.
PointClusters cluster_spatially(const std::vector<glm::vec3>& positions,
                                const std::vector<uint32_t>& indices, const ClusterParams& params,
                                size_t tile_points = kSpatialTilePoints);

}  // namespace mstamp::core
