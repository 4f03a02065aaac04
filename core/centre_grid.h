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
/// never exceeds a few million cells, however far apart the centres are.
class CentreGrid {
  public:
    CentreGrid(const std::vector<glm::dvec3>& centres, double reach);

    /// The centres listed by one cell, in increasing index, as parallel arrays (single
    /// precision) padded to a multiple of kLanes entries; padding has index UINT32_MAX and
    /// lies infinitely far away.
    struct Cell {
        const float* x = nullptr;
        const float* y = nullptr;
        const float* z = nullptr;
        const uint32_t* index = nullptr;
        size_t count = 0;
    };
    static constexpr size_t kLanes = 4;

    /// Candidate centres for a point: a superset of those within `reach`.
    Cell near(const glm::vec3& x) const;

  private:
    glm::vec3 m_origin{0.0f};
    float m_inv_cell = 1.0f;
    int64_t m_dims[3] = {0, 0, 0};
    std::vector<uint32_t> m_start;  // per cell, into the arrays below; one more than the cells
    std::vector<float> m_x, m_y, m_z;
    std::vector<uint32_t> m_index;
};

}  // namespace mstamp::core
