// Dense centre grid with per-cell candidate lists.
#include "core/cluster/centre_grid.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <limits>

namespace mstamp::core {

namespace {
constexpr double kMaxCells = 4.0e6;
}

void CentreGrid::rebuild(const std::vector<glm::dvec3>& centres, double reach) {
    m_empty = centres.empty();
    if (m_empty) return;
    glm::dvec3 lo = centres[0], hi = centres[0];
    for (const glm::dvec3& c : centres) {
        lo = glm::min(lo, c);
        hi = glm::max(hi, c);
    }
    lo -= glm::dvec3(reach);
    hi += glm::dvec3(reach);
    const glm::dvec3 extent = hi - lo;
    // Cells of 2/3 reach: finer cells give shorter lists but a grid that outgrows the caches
    // and costs more to rebuild every frame (reach/3 measured 10-20% slower at the Butterfly
    // Shirt size). Coarser when the centres spread far.
    double cell = reach * (2.0 / 3.0);
    const double volume_cells =
        (extent.x / cell + 1) * (extent.y / cell + 1) * (extent.z / cell + 1);
    if (volume_cells > kMaxCells) cell *= std::cbrt(volume_cells / kMaxCells) * 1.01;
    m_origin = glm::vec3(lo);
    m_inv_cell = float(1.0 / cell);
    const glm::dvec3 origin(m_origin);
    const double inv_cell = double(m_inv_cell);
    for (int a = 0; a < 3; ++a)
        m_dims[a] = std::max<int64_t>(1, int64_t(std::floor(extent[a] * inv_cell)) + 2);
    const size_t cells = size_t(m_dims[0] * m_dims[1] * m_dims[2]);
    m_start.assign(cells + 1, 0);
    // near() locates cells in single precision: widen the reach by its rounding error.
    const double magnitude = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z),
                                       std::abs(hi.x), std::abs(hi.y), std::abs(hi.z)}) +
                             cell;
    const double padded = reach + 8.0 * 1.2e-7 * magnitude;
    const double reach2 = padded * padded;
    // Visits the cells a centre's ball touches (box test refined by the sphere-box distance).
    // The per-axis squared gaps are computed once per centre, and summed in the same order
    // as a per-cell test would, so the cells visited are exactly those of that test. Along a
    // row the gap falls to zero and rises again and the sum grows with it, so the cells that
    // pass are one run: the row is scanned to the end of that run, and skipped when even a
    // zero gap fails.
    auto visit = [&](const glm::dvec3& c, auto&& fn) {
        int64_t b0[3], b1[3];
        thread_local std::vector<double> gap2[3];
        for (int a = 0; a < 3; ++a) {
            b0[a] = std::clamp<int64_t>(
                int64_t(std::floor((c[a] - reach - origin[a]) * inv_cell)) - 1, 0, m_dims[a] - 1);
            b1[a] = std::clamp<int64_t>(
                int64_t(std::floor((c[a] + reach - origin[a]) * inv_cell)) + 1, 0, m_dims[a] - 1);
            gap2[a].resize(size_t(b1[a] - b0[a] + 1));
            for (int64_t i = b0[a]; i <= b1[a]; ++i) {
                const double cmin = origin[a] + double(i) / inv_cell;
                const double cmax = origin[a] + double(i + 1) / inv_cell;
                const double d = c[a] < cmin ? cmin - c[a] : c[a] > cmax ? c[a] - cmax : 0.0;
                gap2[a][size_t(i - b0[a])] = d * d;
            }
        }
        for (int64_t z = b0[2]; z <= b1[2]; ++z) {
            const double dz2 = gap2[2][size_t(z - b0[2])];
            for (int64_t y = b0[1]; y <= b1[1]; ++y) {
                const double dy2 = gap2[1][size_t(y - b0[1])];
                if ((0.0 + dy2) + dz2 > reach2) continue;
                const size_t row = size_t((z * m_dims[1] + y) * m_dims[0]);
                auto inside = [&](int64_t x) {
                    return (gap2[0][size_t(x - b0[0])] + dy2) + dz2 <= reach2;
                };
                int64_t x = b0[0];
                while (x <= b1[0] && !inside(x)) ++x;
                for (; x <= b1[0] && inside(x); ++x) fn(row + size_t(x));
            }
        }
    };
    // The cells of every centre are found once, counted, and replayed for the fill.
    m_visits.clear();
    m_visit_end.resize(centres.size());
    for (size_t i = 0; i < centres.size(); ++i) {
        visit(centres[i], [&](size_t cell_index) {
            m_visits.push_back(uint32_t(cell_index));
            ++m_start[cell_index + 1];
        });
        m_visit_end[i] = uint32_t(m_visits.size());
    }
    // Round each list up to whole blocks; the last block of a list starts as padding.
    m_fill.resize(cells);
    for (size_t i = 0; i < cells; ++i) {
        m_fill[i] = m_start[i] * uint32_t(kLanes);
        m_start[i + 1] = m_start[i] + uint32_t((m_start[i + 1] + kLanes - 1) / kLanes);
    }
    if (m_blocks.size() < m_start[cells]) m_blocks.resize(m_start[cells]);
    Block padding;
    std::fill(std::begin(padding.x), std::end(padding.x), std::numeric_limits<float>::infinity());
    std::fill(std::begin(padding.y), std::end(padding.y), std::numeric_limits<float>::infinity());
    std::fill(std::begin(padding.z), std::end(padding.z), std::numeric_limits<float>::infinity());
    std::fill(std::begin(padding.index), std::end(padding.index), UINT32_MAX);
    for (size_t i = 0; i < cells; ++i)
        if (m_start[i + 1] > m_start[i]) m_blocks[m_start[i + 1] - 1] = padding;
    for (size_t i = 0, k = 0; i < centres.size(); ++i) {
        const float x = float(centres[i].x), y = float(centres[i].y), z = float(centres[i].z);
        for (; k < m_visit_end[i]; ++k) {
            const uint32_t at = m_fill[m_visits[k]]++;
            Block& b = m_blocks[at / kLanes];
            const size_t lane = at % kLanes;
            b.x[lane] = x;
            b.y[lane] = y;
            b.z[lane] = z;
            b.index[lane] = uint32_t(i);
        }
    }
}

}  // namespace mstamp::core
