// Per-cluster member sums of one labelled frame, streamed in point order (tracking's samples).
#pragma once

#include <algorithm>
#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "core/frame.h"
#include "core/tracks.h"

namespace mstamp::core {

/// Counts, means and radii of the clusters of one frame, where the points `points[j]` of the
/// frame carry cluster labels `labels[j]` (UINT32_MAX for none).
///
/// The frame is read once in point order (positions, velocities, normals and features
/// stream through memory) instead of member by member: each fixed block of points sums
/// into its own per-cluster accumulators, and the blocks are added in block order, so the
/// sums do not depend on the thread count. Radii are maxima, which any order gives alike.
/// Memory: per-cluster accumulators for a bounded number of blocks (at most a few times the
/// frame's point count in doubles).
class ClusterSums {
  public:
    /// Starts the sums of the members of clusters 0 .. cluster_count-1 over the points
    /// `points` of the frame. `columns` holds one value per point of the frame in each
    /// feature column. Then every block b in [0, blocks()) adds its points' labels with
    /// add(b, j, c) (blocks may run concurrently, each on its own), and finish() sums up.
    void begin(const Frame& frame, std::span<const uint32_t> points, size_t cluster_count,
               const std::vector<const float*>& columns);
    size_t blocks() const { return m_blocks; }
    /// The positions into `points` of block b: [first, last).
    size_t block_begin(size_t b) const { return b * m_block; }
    size_t block_end(size_t b) const { return std::min(m_points.size(), (b + 1) * m_block); }
    /// Clears block b's accumulators: the first call of the block, before its add() calls.
    void clear_block(size_t b);
    /// Adds point `points[j]` of block b to cluster c.
    [[gnu::always_inline]] void add(size_t b, size_t j, uint32_t c) {
        const uint32_t p = m_points[j];
        double* a = m_acc + (b * m_clusters + c) * m_stride;
        const glm::vec3& x = m_frame->positions[p];
        const glm::vec3& v = m_frame->velocities[p];
        a[0] += 1.0;
        a[1] += double(x.x);
        a[2] += double(x.y);
        a[3] += double(x.z);
        a[4] += double(v.x);
        a[5] += double(v.y);
        a[6] += double(v.z);
        if (m_has_normals) {
            const glm::vec3& nm = m_frame->normals[p];
            a[kNormalAt] += double(nm.x);
            a[kNormalAt + 1] += double(nm.y);
            a[kNormalAt + 2] += double(nm.z);
        }
        for (size_t f = 0; f < m_column_count; ++f)
            a[m_feature_at + f] += double((*m_columns)[f][p]);
    }
    /// Adds the blocks up in block order and finds the radii (and, when asked, the velocity
    /// spreads); `labels[j]` is the cluster of points[j] (UINT32_MAX for none), as added.
    void finish(std::span<const uint32_t> labels, bool with_velocity_spread = false);

    /// All of the above for labels known beforehand.
    void compute(const Frame& frame, std::span<const uint32_t> points,
                 std::span<const uint32_t> labels, size_t cluster_count,
                 const std::vector<const float*>& columns);

    uint32_t count(size_t c) const { return m_count[c]; }
    /// Mean member position (sum times the reciprocal of the count).
    const glm::dvec3& center(size_t c) const { return m_center[c]; }
    /// Largest squared distance from the centre to a member.
    double radius2(size_t c) const { return m_radius2[c]; }
    /// Largest squared distance from the mean velocity to a member's velocity (units/s)², when
    /// finish() was asked for it.
    double velocity_spread2(size_t c) const { return m_spread2[c]; }

    /// The sample of cluster c (which must have members) at frame `frame_number`: centre,
    /// radius, point velocity, normal and feature means; the cluster velocity and the
    /// velocity of the chosen mode are left for the caller.
    ClusterSample sample(size_t c, int frame_number) const;

  private:
    static constexpr size_t kNormalAt = 7;  // count, P, V come first

    /// Per cluster, the largest squared distance of its points' `values` from `mean[c]`:
    /// maxima per block in parallel, then across the blocks in order.
    void max_distance2(const std::vector<glm::vec3>& values, std::span<const uint32_t> labels,
                       const std::vector<glm::dvec3>& mean, std::vector<double>& out);

    const Frame* m_frame = nullptr;
    std::span<const uint32_t> m_points;
    const std::vector<const float*>* m_columns = nullptr;
    size_t m_clusters = 0;
    size_t m_block = 1;
    size_t m_blocks = 0;
    size_t m_stride = 0;  // doubles per accumulator: whole cache lines
    size_t m_feature_at = 0;
    size_t m_column_count = 0;
    bool m_has_normals = false;
    std::vector<uint32_t> m_count;
    std::vector<glm::dvec3> m_center;
    std::vector<double> m_radius2;
    std::vector<double> m_spread2;
    std::vector<double> m_total;    // per cluster: the sums over every block
    std::vector<double> m_partial;  // per block and cluster: count, P, V, (N), features
    double* m_acc = nullptr;        // m_partial's first cache-line boundary
    std::vector<double> m_block_max;  // per block and cluster: max_distance2's partial maxima
};

}  // namespace mstamp::core
