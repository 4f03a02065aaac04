// Uniform-grid neighbour search: counting sort by cell, parallel gather of neighbour lists.
#include "tools/sim/neighbour_grid.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "core/error.h"

namespace mstamp::sim {

NeighbourGrid::NeighbourGrid(const glm::vec3& min, const glm::vec3& max, float cell_size)
    : m_min(min), m_cell(cell_size), m_inv_cell(1.0f / cell_size) {
    MSTAMP_CHECK(cell_size > 0.0f);
    size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
        m_dims[a] = std::max(1, int(std::ceil((max[a] - min[a]) * m_inv_cell)));
        cells *= size_t(m_dims[a]);
    }
    MSTAMP_CHECK(cells < (size_t(1) << 31));
    m_cell_start.assign(cells + 1, 0);
}

uint32_t NeighbourGrid::cell_of(const glm::vec3& p) const {
    int c[3];
    for (int a = 0; a < 3; ++a) {
        const float f = (p[a] - m_min[a]) * m_inv_cell;
        c[a] = f <= 0.0f ? 0 : std::min(m_dims[a] - 1, int(f));
    }
    return uint32_t(c[0] + m_dims[0] * (c[1] + m_dims[1] * c[2]));
}

void NeighbourGrid::append_neighbours(const glm::vec3& p, uint32_t home, uint32_t self,
                                      std::vector<uint32_t>& list) const {
    const float r2 = m_cell * m_cell;
    const int cx = int(home % uint32_t(m_dims[0]));
    const int cy = int((home / uint32_t(m_dims[0])) % uint32_t(m_dims[1]));
    const int cz = int(home / uint32_t(m_dims[0] * m_dims[1]));
    for (int z = std::max(0, cz - 1); z <= std::min(m_dims[2] - 1, cz + 1); ++z)
        for (int y = std::max(0, cy - 1); y <= std::min(m_dims[1] - 1, cy + 1); ++y) {
            const uint32_t row = uint32_t(m_dims[0] * (y + m_dims[1] * z));
            const uint32_t first = m_cell_start[row + uint32_t(std::max(0, cx - 1))];
            const uint32_t end = m_cell_start[row + uint32_t(std::min(m_dims[0] - 1, cx + 1)) + 1];
            // Cells of one row are contiguous in the sorted order, and so are their positions.
            // Every candidate is written and kept only when it is a neighbour: a branch here
            // would be mispredicted for most of them.
            size_t count = list.size();
            list.resize(count + (end - first));
            uint32_t* out = list.data();
            for (uint32_t s = first; s < end; ++s) {
                const uint32_t j = m_sorted[s];
                const glm::vec3 d = p - m_sorted_points[s];
                out[count] = j;
                count += size_t((glm::dot(d, d) < r2) & (j != self));
            }
            list.resize(count);
        }
}

void NeighbourGrid::sort_by_cell(const std::vector<glm::vec3>& points) {
    const size_t n = points.size();
    m_point_cell.resize(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i < r.end(); ++i)
                              m_point_cell[i] = cell_of(points[i]);
                      });
    // Counting sort by cell, stable in point index.
    std::fill(m_cell_start.begin(), m_cell_start.end(), 0);
    for (size_t i = 0; i < n; ++i) ++m_cell_start[m_point_cell[i] + 1];
    for (size_t c = 1; c < m_cell_start.size(); ++c) m_cell_start[c] += m_cell_start[c - 1];
    m_sorted.resize(n);
    std::vector<uint32_t> fill(m_cell_start.begin(), m_cell_start.end() - 1);
    for (size_t i = 0; i < n; ++i) m_sorted[fill[m_point_cell[i]]++] = uint32_t(i);
}

void NeighbourGrid::build(const std::vector<glm::vec3>& points) {
    sort_by_cell(points);
    const size_t n = points.size();
    m_sorted_points.resize(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t s = r.begin(); s < r.end(); ++s)
                              m_sorted_points[s] = points[m_sorted[s]];
                      });
    // One query pass into fixed chunks of points (their size does not depend on the thread
    // count), then the chunks are concatenated in order.
    const size_t chunks = (n + kChunk - 1) / kChunk;
    m_chunk_lists.resize(std::max(m_chunk_lists.size(), chunks));
    m_offsets.assign(n + 1, 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t c = r.begin(); c < r.end(); ++c) {
                              std::vector<uint32_t>& list = m_chunk_lists[c];
                              list.clear();
                              for (size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
                                  const size_t before = list.size();
                                  append_neighbours(points[i], m_point_cell[i], uint32_t(i), list);
                                  m_offsets[i + 1] = list.size() - before;
                              }
                          }
                      });
    for (size_t i = 0; i < n; ++i) m_offsets[i + 1] += m_offsets[i];
    m_list.resize(m_offsets[n]);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t c = r.begin(); c < r.end(); ++c)
                              std::copy(m_chunk_lists[c].begin(), m_chunk_lists[c].end(),
                                        m_list.begin() + long(m_offsets[c * kChunk]));
                      });
}

}  // namespace mstamp::sim
