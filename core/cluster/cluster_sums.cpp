// Per-cluster member sums in fixed point blocks, reduced in block order.
#include "core/cluster/cluster_sums.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>

#include "core/error.h"

namespace mstamp::core {

namespace {

using dvec3 = glm::dvec3;

constexpr size_t kMinBlock = 16384;  // points per block, at least

}  // namespace

void ClusterSums::begin(const Frame& frame, std::span<const uint32_t> points, size_t cluster_count,
                        const std::vector<const float*>& columns) {
    m_frame = &frame;
    m_points = points;
    m_columns = &columns;
    m_column_count = columns.size();
    m_clusters = cluster_count;
    m_has_normals = frame.has_normals();
    m_feature_at = m_has_normals ? kNormalAt + 3 : kNormalAt;
    // Each accumulator fills whole cache lines, so that an addition touches one or two.
    constexpr size_t kLine = 64 / sizeof(double);
    m_stride = (m_feature_at + columns.size() + kLine - 1) / kLine * kLine;
    const size_t n = points.size();
    // Blocks depend on the sizes alone (never on the threads); they grow until the
    // accumulators hold at most about four doubles per point (or a small floor).
    auto blocks_of = [&](size_t b) { return std::max<size_t>(1, (n + b - 1) / b); };
    const size_t budget = std::max<size_t>(4 * n, size_t(1) << 20);
    m_block = kMinBlock;
    while (blocks_of(m_block) > 1 && blocks_of(m_block) * cluster_count * m_stride > budget)
        m_block *= 2;
    m_blocks = blocks_of(m_block);
    m_partial.resize(m_blocks * cluster_count * m_stride + kLine);
    m_acc = m_partial.data();
    while (reinterpret_cast<uintptr_t>(m_acc) % 64 != 0) ++m_acc;
}

void ClusterSums::clear_block(size_t b) {
    double* acc = m_acc + b * m_clusters * m_stride;
    std::fill(acc, acc + m_clusters * m_stride, 0.0);
}

void ClusterSums::finish(std::span<const uint32_t> labels, bool with_velocity_spread) {
    MSTAMP_CHECK(labels.size() == m_points.size());
    const size_t clusters = m_clusters, stride = m_stride;
    m_total.assign(clusters * stride, 0.0);
    m_count.resize(clusters);
    m_center.resize(clusters);
    tbb::parallel_for(size_t(0), clusters, [&](size_t c) {
        double* t = m_total.data() + c * stride;
        for (size_t b = 0; b < m_blocks; ++b) {
            const double* a = m_acc + (b * clusters + c) * stride;
            for (size_t k = 0; k < stride; ++k) t[k] += a[k];
        }
        m_count[c] = uint32_t(t[0]);
        m_center[c] = m_count[c] > 0 ? dvec3(t[1], t[2], t[3]) * (1.0 / t[0]) : dvec3(0.0);
    });

    // Radii need the centres: a second streamed pass.
    max_distance2(m_frame->positions, labels, m_center, m_radius2);
    if (!with_velocity_spread) return;

    // Velocity spreads likewise, around the mean velocities.
    std::vector<dvec3> mean_velocity(clusters, dvec3(0.0));
    for (size_t c = 0; c < clusters; ++c) {
        const double* t = m_total.data() + c * stride;
        if (m_count[c] > 0) mean_velocity[c] = dvec3(t[4], t[5], t[6]) * (1.0 / t[0]);
    }
    max_distance2(m_frame->velocities, labels, mean_velocity, m_spread2);
}

void ClusterSums::max_distance2(const std::vector<glm::vec3>& values, std::span<const uint32_t> labels,
                                const std::vector<dvec3>& mean, std::vector<double>& out) {
    const size_t clusters = m_clusters;
    m_block_max.resize(m_blocks * clusters);
    tbb::parallel_for(size_t(0), m_blocks, [&](size_t b) {
        double* d2 = m_block_max.data() + b * clusters;
        std::fill(d2, d2 + clusters, 0.0);
        for (size_t j = block_begin(b); j < block_end(b); ++j) {
            const uint32_t c = labels[j];
            if (c == UINT32_MAX) continue;
            const dvec3 d = dvec3(values[m_points[j]]) - mean[c];
            d2[c] = std::max(d2[c], glm::dot(d, d));
        }
    });
    out.assign(clusters, 0.0);
    for (size_t b = 0; b < m_blocks; ++b)
        for (size_t c = 0; c < clusters; ++c) out[c] = std::max(out[c], m_block_max[b * clusters + c]);
}

void ClusterSums::compute(const Frame& frame, std::span<const uint32_t> points,
                          std::span<const uint32_t> labels, size_t cluster_count,
                          const std::vector<const float*>& columns) {
    MSTAMP_CHECK(points.size() == labels.size());
    begin(frame, points, cluster_count, columns);
    tbb::parallel_for(size_t(0), m_blocks, [&](size_t b) {
        clear_block(b);
        for (size_t j = block_begin(b); j < block_end(b); ++j)
            if (labels[j] != UINT32_MAX) add(b, j, labels[j]);
    });
    finish(labels);
}

ClusterSample ClusterSums::sample(size_t c, int frame_number) const {
    MSTAMP_CHECK(c < m_clusters && m_count[c] > 0);
    const double* t = m_total.data() + c * m_stride;
    const double inv_n = 1.0 / t[0];
    ClusterSample s;
    s.frame = frame_number;
    s.count = int(m_count[c]);
    s.center = glm::vec3(m_center[c]);
    s.radius = float(std::sqrt(m_radius2[c]));
    s.point_velocity = glm::vec3(dvec3(t[4], t[5], t[6]) * inv_n);
    if (m_has_normals) {
        const dvec3 normal(t[kNormalAt], t[kNormalAt + 1], t[kNormalAt + 2]);
        const double len = glm::length(normal);
        s.normal = glm::vec3(len > 0.0 ? normal / len : dvec3(0.0));
    }
    const size_t columns = m_column_count;
    s.features.resize(columns);
    for (size_t f = 0; f < columns; ++f) s.features[f] = float(t[m_feature_at + f] * inv_n);
    return s;
}

}  // namespace mstamp::core
