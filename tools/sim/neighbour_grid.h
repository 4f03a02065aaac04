// Uniform-grid neighbour search over a bounded box, built and queried in parallel.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace mstamp::sim {

/// Neighbour lists of points inside a box: for every point, the other points closer than the
/// cell size. Lists are ordered by cell (x fastest) and then by point index, so they are
/// identical for any thread count. Points outside the box are binned into its border cells.
class NeighbourGrid {
  public:
    NeighbourGrid(const glm::vec3& min, const glm::vec3& max, float cell_size);

    /// Rebuilds the lists for `points` (counting sort by cell, then a parallel query in chunks).
    void build(const std::vector<glm::vec3>& points);

    size_t point_count() const { return m_offsets.empty() ? 0 : m_offsets.size() - 1; }
    /// Neighbours of point i: [begin(i), end(i)).
    const uint32_t* begin(size_t i) const { return m_list.data() + m_offsets[i]; }
    const uint32_t* end(size_t i) const { return m_list.data() + m_offsets[i + 1]; }
    size_t count(size_t i) const { return m_offsets[i + 1] - m_offsets[i]; }
    float cell_size() const { return m_cell; }

  private:
    uint32_t cell_of(const glm::vec3& p) const;
    void sort_by_cell(const std::vector<glm::vec3>& points);
    static constexpr size_t kChunk = 512;  // points per query task

    /// Appends the neighbours of a point at `p` in cell `home` (excluding `self`) to `list`.
    void append_neighbours(const glm::vec3& p, uint32_t home, uint32_t self,
                           std::vector<uint32_t>& list) const;

    glm::vec3 m_min;
    float m_cell;
    float m_inv_cell;
    int m_dims[3];
    std::vector<uint32_t> m_point_cell;
    std::vector<uint32_t>
        m_cell_start;  // sorted[m_cell_start[c] .. m_cell_start[c+1]) lie in cell c
    std::vector<uint32_t> m_sorted;
    std::vector<glm::vec3> m_sorted_points;  // points in m_sorted order
    std::vector<std::vector<uint32_t>> m_chunk_lists;
    std::vector<size_t> m_offsets;
    std::vector<uint32_t> m_list;
};

}  // namespace mstamp::sim
