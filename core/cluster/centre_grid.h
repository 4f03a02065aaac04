// A uniform grid answering "which centres lie within r of this point" in one cell lookup.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace mstamp::core {

/// A dense uniform grid over a set of centres where each cell lists every centre whose ball
/// of radius `reach` touches the cell, in increasing centre index. `near(x)` therefore holds
/// every centre within `reach` of x (and a few more). The cell size adapts so that the grid
/// never exceeds a few million cells, however far apart the centres are. A grid can be
/// rebuilt for new centres, reusing its buffers (the tracking rebuilds it every frame).
class CentreGrid {
  public:
    CentreGrid() = default;
    CentreGrid(const std::vector<glm::dvec3>& centres, double reach) { rebuild(centres, reach); }

    /// Replaces the centres; the result is the grid the constructor would build.
    void rebuild(const std::vector<glm::dvec3>& centres, double reach);

    static constexpr size_t kLanes = 4;
    /// kLanes consecutive centres of one cell's list (single precision), in one cache line;
    /// padding lanes have index UINT32_MAX and lie infinitely far away.
    struct alignas(64) Block {
        float x[kLanes], y[kLanes], z[kLanes];
        uint32_t index[kLanes];
    };
    /// The centres listed by one cell, in increasing index, as `count` blocks.
    struct Cell {
        const Block* blocks = nullptr;
        size_t count = 0;
    };

    /// Candidate centres for a point: a superset of those within `reach`. Inline: the
    /// tracking asks it for every point of every frame.
    Cell near(const glm::vec3& x) const {
        const size_t cell = cell_of(x);
        if (cell == SIZE_MAX) return {};
        const size_t b = m_start[cell];
        return {m_blocks.data() + b, m_start[cell + 1] - b};
    }

  private:
    /// The cell holding x, or SIZE_MAX outside the grid (or for an empty grid).
    size_t cell_of(const glm::vec3& x) const {
        if (m_empty) return SIZE_MAX;
        int64_t idx[3];
        for (int a = 0; a < 3; ++a) {
            // Truncation is floor here: negative values are rejected first.
            const float f = (x[a] - m_origin[a]) * m_inv_cell;
            if (!(f >= 0.0f && f < float(m_dims[a]))) return SIZE_MAX;
            idx[a] = int64_t(f);
        }
        return size_t((idx[2] * m_dims[1] + idx[1]) * m_dims[0] + idx[0]);
    }

    glm::vec3 m_origin{0.0f};
    float m_inv_cell = 1.0f;
    int64_t m_dims[3] = {0, 0, 0};
    bool m_empty = true;
    std::vector<uint32_t> m_start;      // per cell, into m_blocks; one more than the cells
    std::vector<Block> m_blocks;        // only grows: the first m_start.back() are in use
    std::vector<uint32_t> m_fill;       // per cell, the next free entry while building
    std::vector<uint32_t> m_visits;     // while building: the cells of each centre in turn
    std::vector<uint32_t> m_visit_end;  // per centre, the end of its cells in m_visits
};

}  // namespace mstamp::core
