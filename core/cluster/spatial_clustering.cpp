// Radius-bounded agglomerative clustering over a k-nearest-neighbour graph, region-parallel.
#include "core/cluster/spatial_clustering.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <iterator>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "core/cluster/pair_heap.h"

namespace mstamp::core {

namespace {

using dvec3 = glm::dvec3;

constexpr int kNeighbours = 8;  // k of the neighbour graph
constexpr int64_t kCellBias = int64_t(1) << 20;

/// Packs integer cell coordinates into one sortable key (coordinates clamped to ±2^20;
/// clamping can only put far points into one cell, never separate near ones).
uint64_t cell_key(int64_t x, int64_t y, int64_t z) {
    auto c = [](int64_t v) {
        return uint64_t(std::clamp<int64_t>(v + kCellBias, 0, 2 * kCellBias - 1));
    };
    return (c(x) << 42) | (c(y) << 21) | c(z);
}

glm::i64vec3 cell_of(const glm::vec3& p, double inv_h) {
    return {int64_t(std::floor(double(p.x) * inv_h)), int64_t(std::floor(double(p.y) * inv_h)),
            int64_t(std::floor(double(p.z) * inv_h))};
}

/// Points sorted by cell: cell i holds order[start[i] .. start[i+1]) and has key keys[i].
struct CellIndex {
    std::vector<uint64_t> keys;
    std::vector<uint32_t> start;
    std::vector<uint32_t> order;  // positions into the input list

    /// The cell with this key, or -1.
    int64_t find(uint64_t key) const {
        auto it = std::lower_bound(keys.begin(), keys.end(), key);
        return it != keys.end() && *it == key ? int64_t(it - keys.begin()) : -1;
    }
};

CellIndex build_cells(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                      double h) {
    const double inv_h = 1.0 / h;
    std::vector<std::pair<uint64_t, uint32_t>> keyed(indices.size());
    for (size_t i = 0; i < indices.size(); ++i) {
        const glm::i64vec3 c = cell_of(positions[indices[i]], inv_h);
        keyed[i] = {cell_key(c.x, c.y, c.z), uint32_t(i)};
    }
    // (key, position) pairs are unique: the parallel sort gives the one sorted order.
    tbb::parallel_sort(keyed.begin(), keyed.end());
    CellIndex cells;
    cells.order.resize(keyed.size());
    for (size_t i = 0; i < keyed.size(); ++i) {
        cells.order[i] = keyed[i].second;
        if (i == 0 || keyed[i].first != keyed[i - 1].first) {
            cells.keys.push_back(keyed[i].first);
            cells.start.push_back(uint32_t(i));
        }
    }
    cells.start.push_back(uint32_t(keyed.size()));
    return cells;
}

glm::i64vec3 key_coords(uint64_t key) {
    const uint64_t mask = (uint64_t(1) << 21) - 1;
    return {int64_t((key >> 42) & mask) - kCellBias, int64_t((key >> 21) & mask) - kCellBias,
            int64_t(key & mask) - kCellBias};
}

/// Groups the points into regions that cannot interact: connected components of the occupied
/// cells of size 2·rmax under 26-adjacency. Regions are ordered by their smallest index and
/// hold their indices in increasing order.
std::vector<std::vector<uint32_t>> split_regions(const std::vector<glm::vec3>& positions,
                                                 const std::vector<uint32_t>& indices,
                                                 double rmax) {
    const CellIndex cells = build_cells(positions, indices, 2.0 * rmax);
    const size_t n_cells = cells.keys.size();
    std::vector<uint32_t> parent(n_cells);
    std::iota(parent.begin(), parent.end(), 0u);
    auto root = [&](uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (size_t i = 0; i < n_cells; ++i) {
        const glm::i64vec3 c = key_coords(cells.keys[i]);
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const int64_t j = cells.find(cell_key(c.x + dx, c.y + dy, c.z + dz));
                    if (j < 0 || size_t(j) <= i) continue;
                    const uint32_t a = root(uint32_t(i)), b = root(uint32_t(j));
                    if (a != b) parent[std::max(a, b)] = std::min(a, b);
                }
    }
    // Each point's component, then the points in increasing index order dealt to their
    // components: regions come out ordered by their smallest index, each in increasing order.
    std::vector<uint32_t> component(indices.size());  // by position in `indices`
    std::vector<uint32_t> sizes(n_cells, 0);
    for (size_t i = 0; i < n_cells; ++i) {
        const uint32_t r = root(uint32_t(i));
        sizes[r] += cells.start[i + 1] - cells.start[i];
        for (uint32_t k = cells.start[i]; k < cells.start[i + 1]; ++k)
            component[cells.order[k]] = r;
    }
    std::vector<uint32_t> by_index;  // positions into `indices`, by increasing index
    const bool sorted = std::is_sorted(indices.begin(), indices.end());
    if (!sorted) {
        by_index.resize(indices.size());
        std::iota(by_index.begin(), by_index.end(), 0u);
        tbb::parallel_sort(by_index.begin(), by_index.end(), [&](uint32_t a, uint32_t b) {
            return indices[a] < indices[b] || (indices[a] == indices[b] && a < b);
        });
    }
    std::vector<std::vector<uint32_t>> regions;
    std::vector<int32_t> region_of(n_cells, -1);  // by component root
    for (size_t k = 0; k < indices.size(); ++k) {
        const uint32_t p = sorted ? uint32_t(k) : by_index[k];
        const uint32_t r = component[p];
        if (region_of[r] < 0) {
            region_of[r] = int32_t(regions.size());
            regions.emplace_back().reserve(sizes[r]);
        }
        regions[size_t(region_of[r])].push_back(indices[p]);
    }
    return regions;
}

/// Symmetric k-nearest-neighbour graph of one region (edges no longer than 2·rmax), as
/// adjacency lists over local indices.
/// Fine cells of one region: about four points per occupied cell where the region is
/// three-dimensional; `s` cells span 2·rmax.
struct FineCells {
    std::vector<glm::vec3> pts;  // region points, local order
    CellIndex cells;
    double h = 1.0;
    int s = 1;
};

FineCells build_fine_cells(const std::vector<glm::vec3>& positions,
                           const std::vector<uint32_t>& region, double rmax, size_t coarse_cells) {
    FineCells f;
    const size_t m = region.size();
    const double per_coarse = double(m) / double(std::max<size_t>(coarse_cells, 1));
    f.s = std::clamp(int(std::lround(std::cbrt(per_coarse / 4.0))), 1, 16);
    f.h = 2.0 * rmax / f.s;
    std::vector<uint32_t> local(m);
    std::iota(local.begin(), local.end(), 0u);
    f.pts.resize(m);
    for (size_t i = 0; i < m; ++i) f.pts[i] = positions[region[i]];
    f.cells = build_cells(f.pts, local, f.h);
    return f;
}

std::vector<std::vector<uint32_t>> neighbour_graph(const FineCells& fine, double rmax) {
    const CellIndex& cells = fine.cells;
    const int s = fine.s;
    const size_t m = fine.pts.size();
    const float reach2 = float(4.0 * rmax * rmax);
    // Points in cell order, so that scanning a cell reads contiguous memory.
    std::vector<glm::vec3> sorted(m);
    for (size_t k = 0; k < m; ++k) sorted[k] = fine.pts[cells.order[k]];

    // k nearest neighbours of every point (by local index), computed cell by cell in parallel.
    std::vector<uint32_t> knn(m * kNeighbours, UINT32_MAX);
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, cells.keys.size(), 64),
        [&](const tbb::blocked_range<size_t>& r) {
            std::vector<std::pair<uint32_t, uint32_t>> far;
            auto gather = [&](std::vector<std::pair<uint32_t, uint32_t>>& out,
                              const glm::i64vec3& c, int lo, int hi) {
                out.clear();
                for (int dx = -hi; dx <= hi; ++dx)
                    for (int dy = -hi; dy <= hi; ++dy)
                        for (int dz = -hi; dz <= hi; ++dz) {
                            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) < lo) continue;
                            const int64_t j = cells.find(cell_key(c.x + dx, c.y + dy, c.z + dz));
                            if (j >= 0)
                                out.push_back({cells.start[size_t(j)], cells.start[size_t(j) + 1]});
                        }
            };
            float best_d2[kNeighbours];
            uint32_t best_k[kNeighbours];
            int found = 0;
            // Keeps the kNeighbours smallest (d2, k) candidates, sorted.
            auto offer = [&](float d2, uint32_t k) {
                if (found == kNeighbours && !(d2 < best_d2[found - 1] ||
                                              (d2 == best_d2[found - 1] && k < best_k[found - 1])))
                    return;
                int at = found < kNeighbours ? found++ : kNeighbours - 1;
                while (at > 0 &&
                       (d2 < best_d2[at - 1] || (d2 == best_d2[at - 1] && k < best_k[at - 1]))) {
                    best_d2[at] = best_d2[at - 1];
                    best_k[at] = best_k[at - 1];
                    --at;
                }
                best_d2[at] = d2;
                best_k[at] = k;
            };
            auto scan = [&](const std::vector<std::pair<uint32_t, uint32_t>>& ranges,
                            uint32_t self) {
                const glm::vec3 p = sorted[self];
                for (const auto& [lo, hi] : ranges)
                    for (uint32_t k = lo; k < hi; ++k) {
                        const glm::vec3 d = sorted[k] - p;
                        const float d2 = glm::dot(d, d);
                        if (d2 > reach2 || k == self) continue;
                        offer(d2, k);
                    }
            };
            // The near candidates of one cell (the 27 cells around it), gathered once for all
            // its points as parallel arrays, each neighbour cell padded to whole lanes
            // (padding lies infinitely far away); the home cell comes first.
            std::vector<float> cx, cy, cz;
            std::vector<uint32_t> ck;
            struct Block {
                size_t begin, end;
                int off[3];  // neighbour cell offset from the home cell
            };
            std::vector<Block> blocks;
            bool prune = false;  // cell bounds are exact (no clamped coordinates)
            glm::dvec3 cell_lo(0.0);
            auto gather_near = [&](const glm::i64vec3& c) {
                cx.clear();
                cy.clear();
                cz.clear();
                ck.clear();
                blocks.clear();
                const float inf = std::numeric_limits<float>::infinity();
                auto add = [&](int dx, int dy, int dz) {
                    const int64_t j = cells.find(cell_key(c.x + dx, c.y + dy, c.z + dz));
                    if (j < 0) return;
                    Block b{cx.size(), 0, {dx, dy, dz}};
                    for (uint32_t k = cells.start[size_t(j)]; k < cells.start[size_t(j) + 1]; ++k) {
                        cx.push_back(sorted[k].x);
                        cy.push_back(sorted[k].y);
                        cz.push_back(sorted[k].z);
                        ck.push_back(k);
                    }
                    while (cx.size() % 4 != 0) {
                        cx.push_back(inf);
                        cy.push_back(inf);
                        cz.push_back(inf);
                        ck.push_back(UINT32_MAX);
                    }
                    b.end = cx.size();
                    blocks.push_back(b);
                };
                add(0, 0, 0);
                for (int dx = -1; dx <= 1; ++dx)
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dz = -1; dz <= 1; ++dz)
                            if (dx != 0 || dy != 0 || dz != 0) add(dx, dy, dz);
                const int64_t limit = kCellBias - 4;
                prune = std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z)}) < limit;
                cell_lo = glm::dvec3(c) * fine.h;
            };
            typedef float Lanes4f __attribute__((vector_size(16)));
            typedef int32_t Lanes4i __attribute__((vector_size(16)));
            // Same arithmetic as scan() (d = q - p, then (dx² + dy²) + dz²), four at a time;
            // a lane goes to offer() only when it is within the current k-th distance, and a
            // neighbour cell is skipped when its box lies beyond that distance (with a margin
            // far above float rounding), so the kept set is the one a full scan keeps.
            auto scan_near = [&](uint32_t self) {
                const glm::vec3 p = sorted[self];
                const Lanes4f px = {p.x, p.x, p.x, p.x}, py = {p.y, p.y, p.y, p.y},
                              pz = {p.z, p.z, p.z, p.z};
                double gap2[3][3];  // [axis][offset + 1]: squared distance to that side
                const double h = fine.h;
                for (int a = 0; a < 3; ++a) {
                    const double x = double(p[a]), lo = cell_lo[a], hi = cell_lo[a] + h;
                    const double slack = 1e-5 * (std::abs(x) + std::abs(lo) + h);
                    const double below = std::max(0.0, x - lo - slack);
                    const double above = std::max(0.0, hi - x - slack);
                    gap2[a][0] = below * below;
                    gap2[a][1] = 0.0;
                    gap2[a][2] = above * above;
                }
                for (const Block& b : blocks) {
                    if (prune && found == kNeighbours) {
                        const double box2 =
                            gap2[0][b.off[0] + 1] + gap2[1][b.off[1] + 1] + gap2[2][b.off[2] + 1];
                        const double t = double(std::min(reach2, best_d2[found - 1]));
                        if (box2 * (1.0 - 1e-4) > t) continue;
                    }
                    for (size_t i = b.begin; i < b.end; i += 4) {
                        Lanes4f x, y, z;
                        std::memcpy(&x, cx.data() + i, sizeof x);
                        std::memcpy(&y, cy.data() + i, sizeof y);
                        std::memcpy(&z, cz.data() + i, sizeof z);
                        const Lanes4f dx = x - px, dy = y - py, dz = z - pz;
                        const Lanes4f d2 = dx * dx + dy * dy + dz * dz;
                        const float t =
                            found == kNeighbours ? std::min(reach2, best_d2[found - 1]) : reach2;
                        const Lanes4f thr = {t, t, t, t};
                        const Lanes4i in = ~(d2 > thr);  // NaN goes on to offer(), as in scan()
                        if (!(in[0] | in[1] | in[2] | in[3])) continue;
                        for (int l = 0; l < 4; ++l) {
                            const uint32_t k = ck[i + size_t(l)];
                            if (d2[l] > reach2 || k == self || k == UINT32_MAX) continue;
                            offer(d2[l], k);
                        }
                    }
                }
            };
            for (size_t ci = r.begin(); ci != r.end(); ++ci) {
                const glm::i64vec3 c = key_coords(cells.keys[ci]);
                gather_near(c);
                bool far_gathered = false;
                for (uint32_t k = cells.start[ci]; k < cells.start[ci + 1]; ++k) {
                    found = 0;
                    scan_near(k);
                    // A point with almost no close neighbour looks further, up to 2·rmax.
                    if (found < 2 && s > 1) {
                        if (!far_gathered) gather(far, c, 2, s);
                        far_gathered = true;
                        scan(far, k);
                    }
                    uint32_t* out = &knn[size_t(cells.order[k]) * kNeighbours];
                    for (int i = 0; i < found; ++i) out[i] = cells.order[best_k[i]];
                }
            }
        });
    // adj[a] = knn[a] plus every b with a in knn[b] that is not in knn[a] already: each
    // neighbour once, without sorting (the agglomeration never depends on a list's order:
    // every pick takes the (key, slot) minimum). Each list is allocated once at its final
    // size (growing ~1e5 small lists one push at a time was a large share of the first
    // frame's allocator work).
    auto listed = [&](size_t a, uint32_t b) {
        const uint32_t* l = &knn[a * kNeighbours];
        for (int i = 0; i < kNeighbours && l[i] != UINT32_MAX; ++i)
            if (l[i] == b) return true;
        return false;
    };
    std::vector<uint32_t> degree(m, 0);
    for (size_t a = 0; a < m; ++a)
        for (int i = 0; i < kNeighbours; ++i) {
            const uint32_t b = knn[a * kNeighbours + size_t(i)];
            if (b == UINT32_MAX) break;
            ++degree[a];
            if (!listed(b, uint32_t(a))) ++degree[b];
        }
    std::vector<std::vector<uint32_t>> adj(m);
    for (size_t a = 0; a < m; ++a) {
        adj[a].reserve(degree[a]);
        for (int i = 0; i < kNeighbours; ++i) {
            const uint32_t b = knn[a * kNeighbours + size_t(i)];
            if (b == UINT32_MAX) break;
            adj[a].push_back(b);
        }
    }
    for (size_t a = 0; a < m; ++a)
        for (int i = 0; i < kNeighbours; ++i) {
            const uint32_t b = knn[a * kNeighbours + size_t(i)];
            if (b == UINT32_MAX) break;
            if (!listed(b, uint32_t(a))) adj[b].push_back(uint32_t(a));
        }
    return adj;
}

/// The agglomeration of one region; appends the emitted clusters (as input indices).
///
/// Slots 0..m-1 are the region's points as clusters of one; each merge makes a new slot.
/// What a merge or a partner search reads of a slot sits in one cache line (`Slot`), with
/// the active flags apart in a dense array (neighbour lists hold many inactive entries), and
/// a merged cluster keeps its members' positions in one contiguous list, so that its exact
/// radius is a linear scan rather than a walk through the whole region.
class Agglomeration {
  public:
    Agglomeration(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& region,
                  const ClusterParams& params, size_t coarse_cells)
        : m_region(region),
          m_rmin(params.min_radius()),
          m_rmax(params.max_radius()),
          m_min_points(uint32_t(std::max(1, params.min_points))) {
        const size_t m = region.size();
        m_point_count = uint32_t(m);
        const size_t slots = 2 * m;
        m_slot.resize(slots);
        m_active.assign(slots, 0);
        m_members.resize(m);
        m_heap = PairHeap(slots);
        m_fine = build_fine_cells(positions, region, m_rmax, coarse_cells);
        m_adj = neighbour_graph(m_fine, m_rmax);
        m_adj.resize(slots);
        m_rejected.resize(slots);
        m_parent.resize(slots);
        std::iota(m_parent.begin(), m_parent.end(), 0u);
        for (size_t i = 0; i < m; ++i) {
            Slot& s = m_slot[i];
            s.center = dvec3(m_fine.pts[i]);
            s.count = 1;
            m_active[i] = 1;
        }
        m_slots = uint32_t(m);
    }

    void run(std::vector<std::vector<uint32_t>>& out) {
        for (uint32_t i = 0; i < m_slots; ++i) find_best(i);
        while (!m_heap.empty()) {
            const PairHeap::Node e = m_heap.top();
            if (!m_active[e.b]) {
                find_best(e.a);
                continue;
            }
            // The key bounds the merged radius from above: at most rmax means the merge is
            // allowed without looking at the members.
            double merged_radius = -1.0;
            const double key = merged_key(m_slot[e.a], m_slot[e.b]);
            if (key <= m_rmax || exact_merged_radius(e.a, e.b, &merged_radius))
                merge(e.a, e.b, key <= m_rmax ? -1.0 : merged_radius);
            else
                reject(e.a, e.b);
        }
        for (uint32_t i = 0; i < m_slots; ++i)
            if (m_active[i]) finalize(i);
        for (auto& c : m_emitted) out.push_back(std::move(c));
    }

  private:
    /// What partner searches and merges read of a cluster slot, in one cache line.
    struct alignas(64) Slot {
        dvec3 center{0.0};
        double radius = 0.0;  // exact
        double best_key = 0.0;
        uint32_t count = 0;
        int32_t best = -1;
        uint32_t mark = UINT32_MAX;  // the last merge that listed this slot
    };
    /// A member of a merged cluster: its position (as in the input) and local point index.
    struct Member {
        glm::vec3 position;
        uint32_t point;
    };

    /// Bounding-sphere radius of the union of two clusters around their joint mean.
    static double merged_key(const Slot& a, const Slot& b) {
        const double na = a.count, nb = b.count;
        const dvec3 d = b.center - a.center;
        const double len = glm::length(d);
        return std::max(len * nb / (na + nb) + a.radius, len * na / (na + nb) + b.radius);
    }

    static dvec3 merged_center(const Slot& a, const Slot& b) {
        const double na = a.count, nb = b.count;
        return (a.center * na + b.center * nb) / (na + nb);
    }

    /// Calls fn(member) for every member of slot s (a slot below m_point_count is one point).
    template <class Fn>
    void for_each_member(uint32_t s, Fn&& fn) const {
        if (s < m_point_count) {
            fn(Member{m_fine.pts[s], s});
            return;
        }
        for (const Member& p : m_members[s - m_point_count]) fn(p);
    }

    /// Largest squared distance from `c` to a member of s, stopping early above `limit2`.
    double max_distance2(uint32_t s, const dvec3& c, double limit2) const {
        double r2 = 0.0;
        if (s < m_point_count) {
            const dvec3 d = dvec3(m_fine.pts[s]) - c;
            return glm::dot(d, d);
        }
        for (const Member& p : m_members[s - m_point_count]) {
            const dvec3 d = dvec3(p.position) - c;
            r2 = std::max(r2, glm::dot(d, d));
            if (r2 > limit2) break;
        }
        return r2;
    }

    /// Exact radius of the union; false when it exceeds rmax.
    bool exact_merged_radius(uint32_t a, uint32_t b, double* radius) const {
        const dvec3 c = merged_center(m_slot[a], m_slot[b]);
        const double limit2 = m_rmax * m_rmax;
        double r2 = max_distance2(a, c, limit2);
        if (r2 > limit2) return false;
        r2 = std::max(r2, max_distance2(b, c, limit2));
        if (r2 > limit2) return false;
        *radius = std::sqrt(r2);
        return true;
    }

    void find_best(uint32_t a) {
        std::vector<uint32_t>& adj = m_adj[a];
        const Slot& sa = m_slot[a];
        size_t kept = 0;
        uint32_t pick = UINT32_MAX;
        double pick_key = std::numeric_limits<double>::infinity();
        // Compacts out inactive neighbours first (their flags are dense, their slots are not
        // worth a cache miss), then keeps the (key, id) minimum without branches.
        for (uint32_t b : adj) {
            adj[kept] = b;
            kept += m_active[b];
        }
        adj.resize(kept);
        for (uint32_t b : adj) {
            const double k = merged_key(sa, m_slot[b]);
            const bool take = (k < pick_key) | ((k == pick_key) & (b < pick));
            pick_key = take ? k : pick_key;
            pick = take ? b : pick;
        }
        int32_t best = pick == UINT32_MAX ? -1 : int32_t(pick);
        double best_key = best < 0 ? 0.0 : pick_key;
        if (best < 0 && rescue(a)) {
            for (uint32_t b : adj) {
                const double k = merged_key(m_slot[a], m_slot[b]);
                if (best < 0 || k < best_key || (k == best_key && b < uint32_t(best))) {
                    best = int32_t(b);
                    best_key = k;
                }
            }
        }
        m_slot[a].best = best;
        m_slot[a].best_key = best_key;
        if (best >= 0) {
            m_heap.set(a, best_key, uint32_t(best));
        } else {
            m_heap.remove(a);
            finalize(a);
        }
    }

    /// The slot currently holding a point.
    uint32_t owner(uint32_t point) {
        uint32_t x = point;
        while (m_parent[x] != x) x = m_parent[x] = m_parent[m_parent[x]];
        return x;
    }

    /// The neighbour graph ran out for `a`: looks through the points within 2·rmax of its
    /// centre (the farthest a member of any cluster it could merge with can lie) for active
    /// clusters it has not been rejected by, and adopts them as neighbours.
    bool rescue(uint32_t a) {
        const CellIndex& cells = m_fine.cells;
        const double reach = 2.0 * m_rmax;
        const dvec3 c = m_slot[a].center;
        const double inv_h = 1.0 / m_fine.h;
        const glm::i64vec3 lo(glm::floor((c - dvec3(reach)) * inv_h)),
            hi(glm::floor((c + dvec3(reach)) * inv_h));
        std::vector<uint32_t>& adj = m_adj[a];
        for (int64_t x = lo.x; x <= hi.x; ++x)
            for (int64_t y = lo.y; y <= hi.y; ++y)
                for (int64_t z = lo.z; z <= hi.z; ++z) {
                    const int64_t ci = cells.find(cell_key(x, y, z));
                    if (ci < 0) continue;
                    for (uint32_t k = cells.start[size_t(ci)]; k < cells.start[size_t(ci) + 1];
                         ++k) {
                        const uint32_t p = cells.order[k];
                        if (glm::length(dvec3(m_fine.pts[p]) - c) > reach) continue;
                        const uint32_t o = owner(p);
                        if (o == a || !m_active[o]) continue;
                        adj.push_back(o);
                    }
                }
        std::sort(adj.begin(), adj.end());
        adj.erase(std::unique(adj.begin(), adj.end()), adj.end());
        const std::vector<uint32_t>& rej = m_rejected[a];
        adj.erase(std::remove_if(adj.begin(), adj.end(),
                                 [&](uint32_t b) {
                                     return std::find(rej.begin(), rej.end(), b) != rej.end();
                                 }),
                  adj.end());
        for (uint32_t b : adj) {
            m_adj[b].push_back(a);
            Slot& sb = m_slot[b];
            const double k = merged_key(sb, m_slot[a]);
            if (sb.best < 0 || k < sb.best_key) {
                sb.best = int32_t(a);
                sb.best_key = k;
                m_heap.set(b, k, a);
            }
        }
        return !adj.empty();
    }

    /// Merges the heap's top pair (a, b) into a new slot; `exact_radius` < 0 when it is still
    /// to be computed.
    void merge(uint32_t a, uint32_t b, double exact_radius) {
        const uint32_t c = m_slots++;
        Slot& sa = m_slot[a];
        Slot& sb = m_slot[b];
        Slot& sc = m_slot[c];
        m_parent[a] = m_parent[b] = c;
        sc.center = merged_center(sa, sb);
        sc.count = sa.count + sb.count;
        // The larger list is taken over and the smaller appended (member order does not
        // matter: radii are maxima and emitted lists are sorted).
        std::vector<Member>& members = m_members[c - m_point_count];
        const uint32_t big = sa.count >= sb.count ? a : b, small = big == a ? b : a;
        if (big >= m_point_count) {
            members.swap(m_members[big - m_point_count]);
        } else {
            members.reserve(2);  // two single points
            members.push_back({m_fine.pts[big], big});
        }
        for_each_member(small, [&](const Member& p) { members.push_back(p); });
        if (small >= m_point_count) std::vector<Member>().swap(m_members[small - m_point_count]);
        if (exact_radius < 0.0) {
            // Exact radii keep later keys tight (a bound would compound merge after merge).
            exact_radius =
                std::sqrt(max_distance2(c, sc.center, std::numeric_limits<double>::infinity()));
        }
        sc.radius = exact_radius;
        m_active[a] = m_active[b] = 0;
        m_heap.remove(b);  // a's entry (the top) is handed to c at the end
        m_active[c] = 1;
        // The union of both neighbour lists, each neighbour once (stamped with c, which no
        // other merge uses); its order does not matter: every pick breaks ties by slot. The
        // merged key is symmetric, so one pass both offers c to each neighbour (it may be a
        // better partner than the one the neighbour remembers) and finds c's own best partner.
        std::vector<uint32_t>& adj = m_adj[c];
        adj.reserve(m_adj[a].size() + m_adj[b].size());
        uint32_t pick = UINT32_MAX;
        double pick_key = std::numeric_limits<double>::infinity();
        for (uint32_t s : {a, b})
            for (uint32_t x : m_adj[s]) {
                if (!m_active[x]) continue;
                Slot& sx = m_slot[x];
                if (sx.mark == c) continue;
                sx.mark = c;
                adj.push_back(x);
                m_adj[x].push_back(c);
                const double k = merged_key(sx, sc);
                if (sx.best < 0 || k < sx.best_key) {
                    sx.best = int32_t(c);
                    sx.best_key = k;
                    m_heap.set(x, k, c);
                }
                if (k < pick_key || (k == pick_key && x < pick)) {
                    pick = x;
                    pick_key = k;
                }
            }
        std::vector<uint32_t>().swap(m_adj[a]);
        std::vector<uint32_t>().swap(m_adj[b]);
        std::vector<uint32_t>().swap(m_rejected[a]);
        std::vector<uint32_t>().swap(m_rejected[b]);
        if (pick == UINT32_MAX) {
            m_heap.remove(a);
            find_best(c);  // no neighbour: look further or finalize
            return;
        }
        sc.best = int32_t(pick);
        sc.best_key = pick_key;
        m_heap.replace(a, c, pick_key, pick);
    }

    /// The closest pair cannot merge: emit those big enough, let small ones look elsewhere.
    void reject(uint32_t a, uint32_t b) {
        auto drop_edge = [&](uint32_t from, uint32_t to) {
            std::vector<uint32_t>& adj = m_adj[from];
            adj.erase(std::remove(adj.begin(), adj.end(), to), adj.end());
        };
        drop_edge(a, b);
        drop_edge(b, a);
        m_rejected[a].push_back(b);
        m_rejected[b].push_back(a);
        for (uint32_t s : {a, b}) {
            if (!m_active[s]) continue;
            if (is_valid(s))
                emit(s);
            else
                find_best(s);
        }
    }

    bool is_valid(uint32_t s) const {
        return m_slot[s].radius >= m_rmin && m_slot[s].count >= m_min_points;
    }

    /// No partner is left: emit the cluster when it is valid, otherwise leave its points out.
    void finalize(uint32_t s) {
        if (!m_active[s]) return;
        if (is_valid(s)) {
            emit(s);
        } else {
            m_active[s] = 0;
            m_heap.remove(s);
        }
    }

    void emit(uint32_t s) {
        m_active[s] = 0;
        m_heap.remove(s);
        std::vector<uint32_t> members;
        members.reserve(m_slot[s].count);
        for_each_member(s, [&](const Member& p) { members.push_back(m_region[p.point]); });
        std::sort(members.begin(), members.end());
        m_emitted.push_back(std::move(members));
    }

    const std::vector<uint32_t>& m_region;
    double m_rmin, m_rmax;
    uint32_t m_min_points;
    uint32_t m_point_count = 0;
    std::vector<Slot> m_slot;
    std::vector<uint8_t> m_active;  // per slot, apart from Slot: scans test it for every entry
    std::vector<std::vector<Member>> m_members;  // per merged slot (slot - m_point_count)
    std::vector<std::vector<uint32_t>> m_adj;
    std::vector<std::vector<uint32_t>> m_rejected;  // partners this slot was rejected by
    std::vector<uint32_t> m_parent;                 // slot union-find: point -> current slot
    FineCells m_fine;
    uint32_t m_slots = 0;
    PairHeap m_heap{0};
    std::vector<std::vector<uint32_t>> m_emitted;
};

size_t count_coarse_cells(const std::vector<glm::vec3>& positions,
                          const std::vector<uint32_t>& region, double rmax) {
    const double inv_h = 1.0 / (2.0 * rmax);
    std::vector<uint64_t> keys(region.size());
    for (size_t i = 0; i < region.size(); ++i) {
        const glm::i64vec3 c = cell_of(positions[region[i]], inv_h);
        keys[i] = cell_key(c.x, c.y, c.z);
    }
    tbb::parallel_sort(keys.begin(), keys.end());
    return size_t(std::unique(keys.begin(), keys.end()) - keys.begin());
}

/// Spreads the low 10 bits of v to every third bit.
uint32_t spread_bits(uint32_t v) {
    v &= 0x3ffu;
    v = (v | (v << 16)) & 0x030000ffu;
    v = (v | (v << 8)) & 0x0300f00fu;
    v = (v | (v << 4)) & 0x030c30c3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
}

/// `points` in Morton order of their positions (1024 steps along the bounding box's longest
/// side), then by index: the order a tile numbers its points in, so that neighbours lie
/// close in memory (input order can be spatially random). It decides nothing but ties
/// between equal merge keys.
std::vector<uint32_t> spatial_order(const std::vector<glm::vec3>& positions,
                                    std::vector<uint32_t> points) {
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-lo);
    for (uint32_t i : points) {
        lo = glm::min(lo, positions[i]);
        hi = glm::max(hi, positions[i]);
    }
    const float side = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    const float scale = side > 0.0f ? 1023.0f / side : 0.0f;
    std::vector<std::pair<uint32_t, uint32_t>> keyed(points.size());
    for (size_t k = 0; k < points.size(); ++k) {
        const glm::vec3 q = (positions[points[k]] - lo) * scale;
        auto step = [](float v) { return v > 0.0f ? uint32_t(std::min(v, 1023.0f)) : 0u; };
        keyed[k] = {
            spread_bits(step(q.x)) | (spread_bits(step(q.y)) << 1) | (spread_bits(step(q.z)) << 2),
            points[k]};
    }
    std::sort(keyed.begin(), keyed.end());
    for (size_t k = 0; k < points.size(); ++k) points[k] = keyed[k].second;
    return points;
}

/// Cuts `points` (input indices) by recursive bisection until every piece holds at most
/// `limit` points: the cut is at the median of the longest bounding-box axis (the lower
/// axis on ties), by the order (coordinate, index), so it depends only on the data. Returns
/// the pieces lower half first, each in spatial_order.
std::vector<std::vector<uint32_t>> bisect(const std::vector<glm::vec3>& positions,
                                          std::vector<uint32_t> points, size_t limit) {
    std::vector<std::vector<uint32_t>> tiles;
    if (points.size() <= limit) {
        tiles.push_back(spatial_order(positions, std::move(points)));
        return tiles;
    }
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-lo);
    for (uint32_t i : points) {
        lo = glm::min(lo, positions[i]);
        hi = glm::max(hi, positions[i]);
    }
    const glm::vec3 extent = hi - lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                     : extent.y >= extent.z                       ? 1
                                                                  : 2;
    const size_t mid = points.size() / 2;
    std::nth_element(points.begin(), points.begin() + std::ptrdiff_t(mid), points.end(),
                     [&](uint32_t a, uint32_t b) {
                         const float pa = positions[a][axis], pb = positions[b][axis];
                         return pa < pb || (pa == pb && a < b);
                     });
    std::vector<uint32_t> upper(points.begin() + std::ptrdiff_t(mid), points.end());
    points.resize(mid);
    std::vector<std::vector<uint32_t>> upper_tiles;
    tbb::parallel_invoke([&] { tiles = bisect(positions, std::move(points), limit); },
                         [&] { upper_tiles = bisect(positions, std::move(upper), limit); });
    for (std::vector<uint32_t>& t : upper_tiles) tiles.push_back(std::move(t));
    return tiles;
}

using ClusterLists = std::vector<std::vector<uint32_t>>;

/// One pass: regions in parallel, those above `tile_points` cut into tiles clustered in
/// parallel too. Appends the clusters to `out` in region order (a tiled region's tiles in
/// bisection order) and the points tiles left unclustered to `leftovers`.
void cluster_pass(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                  const ClusterParams& params, size_t tile_points, ClusterLists& out,
                  std::vector<uint32_t>& leftovers) {
    const double rmax = params.max_radius();
    std::vector<std::vector<uint32_t>> parts = split_regions(positions, indices, rmax);
    std::vector<uint8_t> is_tile(parts.size(), 0);
    if (std::any_of(parts.begin(), parts.end(),
                    [&](const std::vector<uint32_t>& r) { return r.size() > tile_points; })) {
        std::vector<std::vector<uint32_t>> cut;
        std::vector<uint8_t> cut_is_tile;
        for (std::vector<uint32_t>& region : parts) {
            if (region.size() <= tile_points) {
                cut.push_back(std::move(region));
                cut_is_tile.push_back(0);
                continue;
            }
            for (std::vector<uint32_t>& tile : bisect(positions, std::move(region), tile_points))
                cut.push_back(std::move(tile));
            cut_is_tile.resize(cut.size(), 1);
        }
        parts = std::move(cut);
        is_tile = std::move(cut_is_tile);
    }
    std::vector<ClusterLists> per_part(parts.size());
    std::vector<std::vector<uint32_t>> left_per_part(parts.size());
    tbb::parallel_for(size_t(0), parts.size(), [&](size_t r) {
        const std::vector<uint32_t>& part = parts[r];
        // A lone point has radius 0 < rmin: it is never a cluster.
        if (part.size() >= 2) {
            Agglomeration agg(positions, part, params, count_coarse_cells(positions, part, rmax));
            agg.run(per_part[r]);
        }
        if (!is_tile[r]) return;
        std::vector<uint32_t> sorted_part(part);
        std::sort(sorted_part.begin(), sorted_part.end());
        std::vector<uint32_t> taken;
        for (const std::vector<uint32_t>& c : per_part[r])
            taken.insert(taken.end(), c.begin(), c.end());
        std::sort(taken.begin(), taken.end());
        std::set_difference(sorted_part.begin(), sorted_part.end(), taken.begin(), taken.end(),
                            std::back_inserter(left_per_part[r]));
    });
    for (ClusterLists& clusters : per_part)
        for (std::vector<uint32_t>& c : clusters) out.push_back(std::move(c));
    for (const std::vector<uint32_t>& l : left_per_part)
        leftovers.insert(leftovers.end(), l.begin(), l.end());
}

}  // namespace

PointClusters cluster_spatially(const std::vector<glm::vec3>& positions,
                                const std::vector<uint32_t>& indices, const ClusterParams& params,
                                size_t tile_points) {
    MSTAMP_CHECK(params.radius > 0.0 && params.tolerance >= 0.0 && params.tolerance < 1.0);
    MSTAMP_CHECK(tile_points >= 1);
    PointClusters result;
    if (indices.empty()) return result;
    ClusterLists clusters;
    std::vector<uint32_t> leftovers;
    cluster_pass(positions, indices, params, tile_points, clusters, leftovers);
    if (!leftovers.empty()) {
        // The points tiles left out, clustered once more untiled: clusters may straddle
        // tile borders here.
        std::sort(leftovers.begin(), leftovers.end());
        std::vector<uint32_t> none;
        cluster_pass(positions, leftovers, params, std::numeric_limits<size_t>::max(), clusters,
                     none);
    }
    for (const std::vector<uint32_t>& c : clusters) {
        result.members.insert(result.members.end(), c.begin(), c.end());
        result.offsets.push_back(uint32_t(result.members.size()));
    }
    return result;
}

}  // namespace mstamp::core
