// Space-time clustering: per-frame advection, deferred-acceptance assignment, births and events.
#include "core/cluster/tracking.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <numeric>
#include <span>

#include "core/cluster/centre_grid.h"
#include "core/cluster/cluster_sums.h"
#include "core/error.h"
#include "core/cluster/spatial_clustering.h"

namespace mstamp::core {

namespace {

using dvec3 = glm::dvec3;

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

/// A point's choice: a cluster (UINT32_MAX for none) and its squared distance.
struct Choice {
    float d2 = 0.0f;
    uint32_t cluster = UINT32_MAX;
    bool operator<(const Choice& o) const {
        return d2 < o.d2 || (d2 == o.d2 && cluster < o.cluster);
    }
};

typedef float Lanes4f __attribute__((vector_size(16)));
typedef int32_t Lanes4i __attribute__((vector_size(16)));

// Lane permutations: GCC spells them __builtin_shuffle, clang __builtin_shufflevector.
template <typename V>
V swap_pairs(V v) {
#if defined(__clang__)
    return __builtin_shufflevector(v, v, 1, 0, 3, 2);
#else
    return __builtin_shuffle(v, Lanes4i{1, 0, 3, 2});
#endif
}
template <typename V>
V swap_halves(V v) {
#if defined(__clang__)
    return __builtin_shufflevector(v, v, 2, 3, 0, 1);
#else
    return __builtin_shuffle(v, Lanes4i{2, 3, 0, 1});
#endif
}

/// The nearest predicted centre within rmax²: the first choice of every point, four centres
/// at a time without branches. `above` is the smallest float above rmax² (the caller finds it
/// once per frame). Each lane keeps its first minimum (lowest index) and the lanes are reduced
/// by (distance, index), so the result is the scalar (d2, index) minimum.
Choice first_choice(const CentreGrid& grid, const glm::vec3& x, float above) {
    static_assert(CentreGrid::kLanes == 4);
    const CentreGrid::Cell cell = grid.near(x);
    const float inf = std::numeric_limits<float>::infinity();
    // Each lane starts at `above`, so "closer than the lane's best" alone also means "within
    // rmax²"; a lane that never takes keeps index -1.
    Lanes4f best_d2 = {above, above, above, above};
    Lanes4i best = {-1, -1, -1, -1};
    const Lanes4f px = {x.x, x.x, x.x, x.x}, py = {x.y, x.y, x.y, x.y}, pz = {x.z, x.z, x.z, x.z};
    for (size_t i = 0; i < cell.count; ++i) {
        const CentreGrid::Block& b = cell.blocks[i];
        Lanes4f cx, cy, cz;
        Lanes4i ci;
        std::memcpy(&cx, b.x, sizeof cx);
        std::memcpy(&cy, b.y, sizeof cy);
        std::memcpy(&cz, b.z, sizeof cz);
        std::memcpy(&ci, b.index, sizeof ci);
        const Lanes4f dx = px - cx, dy = py - cy, dz = pz - cz;
        const Lanes4f d2 = dx * dx + dy * dy + dz * dz;
        const Lanes4i take = d2 < best_d2;
        best_d2 = take ? d2 : best_d2;
        best = take ? ci : best;
    }
    // Across lanes in registers: the smallest distance, then the lowest index holding it
    // (lanes that took no centre hold their start value and index -1, mapped above all).
    Lanes4f m = best_d2 < swap_pairs(best_d2) ? best_d2 : swap_pairs(best_d2);
    m = m < swap_halves(m) ? m : swap_halves(m);
    const Lanes4i none = {INT32_MAX, INT32_MAX, INT32_MAX, INT32_MAX};
    Lanes4i id = ((best_d2 == m) & (best >= 0)) ? best : none;
    id = id < swap_pairs(id) ? id : swap_pairs(id);
    id = id < swap_halves(id) ? id : swap_halves(id);
    Choice result;
    result.d2 = inf;
    if (id[0] != INT32_MAX) result = {m[0], uint32_t(id[0])};
    return result;
}

/// The nearest predicted centre within `rmax2` that `accept(choice)` takes and that comes after
/// `after` (when given) in (distance, index) order.
template <class Accept>
Choice filtered_choice(const CentreGrid& grid, const glm::vec3& x, float rmax2,
                       const Choice* after, Accept&& accept) {
    Choice best;
    best.d2 = std::numeric_limits<float>::infinity();
    const CentreGrid::Cell cell = grid.near(x);
    for (size_t i = 0; i < cell.count; ++i) {
        const CentreGrid::Block& b = cell.blocks[i];
        for (size_t l = 0; l < CentreGrid::kLanes; ++l) {
            if (b.index[l] == UINT32_MAX) continue;
            const float dx = x.x - b.x[l], dy = x.y - b.y[l], dz = x.z - b.z[l];
            const Choice here{dx * dx + dy * dy + dz * dz, b.index[l]};
            if (here.d2 > rmax2 || (after && !(*after < here))) continue;
            if (here < best && accept(here)) best = here;
        }
    }
    return best;
}

/// The nearest predicted centre within `rmax2` that comes after `after` in (distance, index)
/// order: a rejected point tries its next cluster.
Choice next_choice(const CentreGrid& grid, const glm::vec3& x, float rmax2, const Choice& after) {
    return filtered_choice(grid, x, rmax2, &after, [](const Choice&) { return true; });
}

}  // namespace

void validate_cluster_params(const ClusterParams& params, const std::string& where) {
    if (!(std::isfinite(params.radius) && params.radius > 0.0))
        throw Error(where, "radius must be > 0, got " + number(params.radius));
    if (!(std::isfinite(params.tolerance) && params.tolerance >= 0.0 && params.tolerance < 1.0))
        throw Error(where, "tolerance must be in [0, 1), got " + number(params.tolerance));
    if (!(std::isfinite(params.max_velocity) && params.max_velocity > 0.0))
        throw Error(where, "max velocity must be > 0, got " + number(params.max_velocity));
    if (params.min_points < 1)
        throw Error(where, "min points must be >= 1, got " + std::to_string(params.min_points));
    if (params.grace < 0)
        throw Error(where, "grace must be >= 0 frames, got " + std::to_string(params.grace));
    if (params.max_velocity_spread &&
        !(std::isfinite(*params.max_velocity_spread) && *params.max_velocity_spread > 0.0))
        throw Error(where, "max velocity spread must be > 0 units/s, got " +
                               number(*params.max_velocity_spread));
    if (const std::optional<ScreenCamera>& cam = params.screen) {
        if (cam->image_height < 1)
            throw Error(where, "the camera's image height must be >= 1 pixel, got " +
                                   std::to_string(cam->image_height));
        if (cam->poses.empty()) throw Error(where, "the camera has no poses");
        for (const ScreenCamera::Pose& p : cam->poses)
            if (!(p.fov_degrees > 0.0 && p.fov_degrees < 180.0) ||
                !(std::abs(glm::length(p.forward) - 1.0) < 1e-6) ||
                !std::isfinite(p.position.x + p.position.y + p.position.z))
                throw Error(where, "the camera needs a field of view in (0, 180) degrees, a unit "
                                   "view direction and a finite position at every frame");
    }
}

SpaceTimeClustering::SpaceTimeClustering(const ClusterParams& params, double fps)
    : m_params(params), m_fps(fps) {
    validate_cluster_params(params, "clustering");
    if (!(std::isfinite(fps) && fps > 0.0))
        throw Error("clustering", "fps must be > 0, got " + number(fps));
}

std::vector<const float*> SpaceTimeClustering::feature_columns(const FeatureTable& features,
                                                               const Frame& frame) {
    const std::string where = "frame " + std::to_string(frame.frame);
    if (features.point_count != frame.size() &&
        !(features.columns.empty() && features.point_count == 0))
        throw Error(where, "feature table has " + std::to_string(features.point_count) +
                               " points, frame has " + std::to_string(frame.size()));
    for (const Attribute& c : features.columns)
        if (c.values.size() != frame.size())
            throw Error(where, "feature column '" + c.name + "' has " +
                                   std::to_string(c.values.size()) + " values, frame has " +
                                   std::to_string(frame.size()) + " points");
    if (!m_started) {
        m_feature_names.clear();
        for (const Attribute& c : features.columns) {
            if (std::find(m_feature_names.begin(), m_feature_names.end(), c.name) !=
                m_feature_names.end())
                throw Error(where, "feature column '" + c.name + "' appears twice");
            m_feature_names.push_back(c.name);
        }
    }
    if (features.columns.size() != m_feature_names.size())
        throw Error(where, "feature table has " + std::to_string(features.columns.size()) +
                               " columns, the first frame had " +
                               std::to_string(m_feature_names.size()));
    std::vector<const float*> columns;
    for (const std::string& name : m_feature_names) {
        const Attribute* a = features.find(name);
        if (!a)
            throw Error(where, "feature column '" + name + "' is missing (the first frame had it)");
        columns.push_back(a->values.data());
    }
    return columns;
}

ClusterSample SpaceTimeClustering::make_sample(const Frame& frame,
                                               const std::vector<uint32_t>& members,
                                               const std::vector<const float*>& columns,
                                               const glm::vec3* positions) const {
    ClusterSample s;
    s.frame = frame.frame;
    s.count = int(members.size());
    const double inv_n = 1.0 / double(members.size());
    dvec3 center(0.0), velocity(0.0), normal(0.0);
    thread_local std::vector<glm::vec3> own;
    if (!positions) {
        own.resize(members.size());
        for (size_t i = 0; i < members.size(); ++i) own[i] = frame.positions[members[i]];
        positions = own.data();
    }
    const std::span<const glm::vec3> gathered(positions, members.size());
    for (size_t i = 0; i < members.size(); ++i) {
        center += dvec3(gathered[i]);
        velocity += dvec3(frame.velocities[members[i]]);
    }
    center *= inv_n;
    double r2 = 0.0;
    for (const glm::vec3& x : gathered) {
        const dvec3 d = dvec3(x) - center;
        r2 = std::max(r2, glm::dot(d, d));
    }
    if (frame.has_normals()) {
        for (uint32_t p : members) normal += dvec3(frame.normals[p]);
        const double len = glm::length(normal);
        normal = len > 0.0 ? normal / len : dvec3(0.0);
    }
    s.center = glm::vec3(center);
    s.radius = float(std::sqrt(r2));
    s.point_velocity = glm::vec3(velocity * inv_n);
    s.normal = glm::vec3(normal);
    s.features.resize(columns.size());
    for (size_t f = 0; f < columns.size(); ++f) {
        double sum = 0.0;
        for (uint32_t p : members) sum += double(columns[f][p]);
        s.features[f] = float(sum * inv_n);
    }
    return s;
}

std::vector<int32_t> SpaceTimeClustering::add_frame(const Frame& frame,
                                                    const std::vector<uint8_t>& selected,
                                                    const FeatureTable& features) {
    const std::string where = "frame " + std::to_string(frame.frame);
    if (m_started && frame.frame != m_last_frame + 1)
        throw Error(where, "frames must follow each other, the previous one was " +
                               std::to_string(m_last_frame));
    if (!selected.empty() && selected.size() != frame.size())
        throw Error(where, "selection has " + std::to_string(selected.size()) +
                               " entries, frame has " + std::to_string(frame.size()) + " points");
    if (!frame.has_velocities() && frame.size() > 0)
        throw Error(where, "the frame has no velocities");
    if (frame.has_normals() && frame.normals.size() != frame.size())
        throw Error(where, "the frame has " + std::to_string(frame.normals.size()) +
                               " normals for " + std::to_string(frame.size()) + " points");
    const std::vector<const float*> columns = feature_columns(features, frame);
    if (!m_started) {
        m_started = true;
        m_first_frame = frame.frame;
    }
    m_last_frame = frame.frame;

    const double rmin = m_params.min_radius(), rmax = m_params.max_radius();
    const double step = m_params.max_velocity / m_fps;  // largest centre displacement per frame
    const size_t min_points = size_t(std::max(1, m_params.min_points));
    std::vector<uint32_t> sel;
    if (selected.empty()) {
        sel.resize(frame.size());
        std::iota(sel.begin(), sel.end(), 0u);
    } else {
        sel.reserve(frame.size());
        for (size_t i = 0; i < frame.size(); ++i)
            if (selected[i]) sel.push_back(uint32_t(i));
    }

    // 1. Predict every live centre by its velocity, never farther than max_velocity allows.
    const size_t n_live = m_live.size();
    std::vector<dvec3> predicted(n_live);
    for (size_t c = 0; c < n_live; ++c) {
        dvec3 d = m_live[c].velocity / m_fps;
        const double len = glm::length(d);
        if (len > step) d *= step / len;
        predicted[c] = m_live[c].center + d;
    }

    // 2. Deferred acceptance: points propose nearest first; each cluster keeps its nearest
    //    proposers while radius and displacement stay within bounds.
    // With a camera the bounds are per cluster, at its own depth: for proposals at its
    // predicted centre, for its radius at its centre, and the grid reaches the largest.
    const bool with_screen = m_params.screen.has_value();
    auto rmax_at = [&](const dvec3& p) {
        return with_screen ? rmax * m_params.screen->world_per_pixel(p, frame.frame) : rmax;
    };
    auto rmin_at = [&](const dvec3& p) {
        return with_screen ? rmin * m_params.screen->world_per_pixel(p, frame.frame) : rmin;
    };
    std::vector<float> reach2_of;  // with a camera: per live cluster, its rmax² at its prediction
    double grid_rmax = rmax;
    if (with_screen) {
        grid_rmax = rmax * ScreenCamera::kMinDepth;
        reach2_of.resize(n_live);
        for (size_t c = 0; c < n_live; ++c) {
            const double r = rmax_at(predicted[c]);
            reach2_of[c] = float(r * r);
            grid_rmax = std::max(grid_rmax, r);
        }
    }
    m_grid.rebuild(predicted, grid_rmax);
    const CentreGrid& grid = m_grid;
    const float rmax2 = float(grid_rmax * grid_rmax);
    const float rmax2_above = std::nextafter(rmax2, std::numeric_limits<float>::infinity());
    std::vector<Choice> tried(sel.size());    // the cluster each point proposed to last
    std::vector<uint32_t> first(sel.size());  // the cluster each point proposed to first
    // Most clusters keep every first proposer: their sums, taken in point order while the
    // proposals are made, settle them without gathering their members. Only the others go
    // through deferred acceptance.
    // With a velocity spread bound S a point proposes only to clusters whose mean velocity
    // (of the previous frame) lies within S of its own.
    const bool with_spread = m_params.max_velocity_spread.has_value();
    const double spread2 = with_spread ? *m_params.max_velocity_spread * *m_params.max_velocity_spread
                                       : 0.0;
    const bool filtered = with_spread || with_screen;
    auto fits = [&](size_t j) {
        return [&, v = dvec3(frame.velocities[sel[j]])](const Choice& here) {
            if (with_screen && here.d2 > reach2_of[here.cluster]) return false;
            if (!with_spread) return true;
            const dvec3 d = v - m_live[here.cluster].point_velocity;
            return glm::dot(d, d) <= spread2;
        };
    };
    auto next_proposal = [&](size_t j) {
        const glm::vec3& x = frame.positions[sel[j]];
        return filtered ? filtered_choice(grid, x, rmax2, &tried[j], fits(j))
                        : next_choice(grid, x, rmax2, tried[j]);
    };
    // The nearest centre of all, when it fits, is also the nearest that fits: the vectorised
    // search settles most points and the filtered one runs only for the others.
    auto first_proposal = [&](size_t j) {
        const glm::vec3& x = frame.positions[sel[j]];
        const Choice nearest = first_choice(grid, x, rmax2_above);
        if (!filtered || nearest.cluster == UINT32_MAX || fits(j)(nearest)) return nearest;
        return filtered_choice(grid, x, rmax2, nullptr, fits(j));
    };
    m_sums.begin(frame, sel, n_live, columns);
    tbb::parallel_for(size_t(0), m_sums.blocks(), [&](size_t b) {
        m_sums.clear_block(b);
        for (size_t j = m_sums.block_begin(b); j != m_sums.block_end(b); ++j) {
            tried[j] = first_proposal(j);
            first[j] = tried[j].cluster;
            if (first[j] != UINT32_MAX) m_sums.add(b, j, first[j]);
        }
    });
    m_sums.finish(first, with_spread);
    std::vector<std::vector<uint32_t>> holdings(n_live);
    std::vector<uint8_t> reordered(n_live, 0);
    std::vector<uint32_t> dirty;
    for (size_t c = 0; c < n_live; ++c)
        if (m_sums.count(c) > 0 && (glm::length(m_sums.center(c) - m_live[c].center) > step ||
                                    m_sums.radius2(c) > rmax_at(m_sums.center(c)) *
                                                            rmax_at(m_sums.center(c)) ||
                                    (with_spread && m_sums.velocity_spread2(c) > spread2)))
            dirty.push_back(uint32_t(c));
    // The member lists of the clusters deferred acceptance looks at, in increasing point
    // order: built on demand, each from one pass over the first proposals (a cluster that
    // was never settled still holds exactly its first proposers).
    std::vector<uint8_t> built(n_live, 0);
    auto build = [&](const std::vector<uint32_t>& wanted) {
        std::vector<uint8_t> now(n_live, 0);
        for (uint32_t c : wanted)
            if (!built[c]) now[c] = built[c] = 1;
        for (size_t j = 0; j < sel.size(); ++j)
            if (first[j] != UINT32_MAX && now[first[j]]) holdings[first[j]].push_back(uint32_t(j));
    };
    if (!dirty.empty()) {
        // A point a dirty cluster rejects lies within rmax of its prediction and proposes
        // next to a cluster within rmax of the point: those clusters are built at once.
        std::vector<uint32_t> wanted = dirty;
        const double reach2 = 4.0 * grid_rmax * grid_rmax * 1.0001;
        for (uint32_t c : dirty)
            for (size_t o = 0; o < n_live; ++o) {
                const dvec3 d = predicted[o] - predicted[c];
                if (o != c && glm::dot(d, d) <= reach2) wanted.push_back(uint32_t(o));
            }
        build(wanted);
    }
    std::vector<std::vector<uint32_t>> rejected(n_live);
    std::vector<ClusterSample> samples(n_live);
    std::vector<std::vector<uint32_t>> members(n_live);
    std::vector<uint8_t> sampled(n_live, 0);  // samples[c] holds c's final members
    std::vector<uint8_t> settled(n_live, 0);  // holdings[c], not m_sums, decides c
    auto dist2 = [&](uint32_t c, uint32_t j) {
        const dvec3 d = dvec3(frame.positions[sel[j]]) - predicted[c];
        return glm::dot(d, d);
    };
    // The largest squared velocity distance from the mean of the points sel[list[i]].
    auto velocity_spread2 = [&](const auto& list, auto point_of) {
        dvec3 mean(0.0);
        for (const auto& e : list) mean += dvec3(frame.velocities[sel[point_of(e)]]);
        mean /= double(list.size());
        double s2 = 0.0;
        for (const auto& e : list) {
            const dvec3 d = dvec3(frame.velocities[sel[point_of(e)]]) - mean;
            s2 = std::max(s2, glm::dot(d, d));
        }
        return std::pair{s2, mean};
    };
    auto settle = [&](uint32_t c) {
        std::vector<uint32_t>& h = holdings[c];
        rejected[c].clear();
        settled[c] = 1;
        const dvec3 prev = m_live[c].center;
        // Members are scattered through the frame: gather their positions once.
        thread_local std::vector<glm::vec3> gathered;
        gathered.resize(h.size());
        for (size_t i = 0; i < h.size(); ++i) gathered[i] = frame.positions[sel[h[i]]];
        dvec3 sum(0.0);
        for (const glm::vec3& x : gathered) sum += dvec3(x);
        dvec3 center = sum / double(h.size());
        if (glm::length(center - prev) <= step) {
            double r2 = 0.0;
            for (const glm::vec3& x : gathered) {
                const dvec3 d = dvec3(x) - center;
                r2 = std::max(r2, glm::dot(d, d));
            }
            const double rmax_c = rmax_at(center);
            if (r2 <= rmax_c * rmax_c &&
                (!with_spread || velocity_spread2(h, [](uint32_t j) { return j; }).first <= spread2)) {
                // Kept as first proposed (the usual case): sample it while the positions
                // are at hand. A cluster that takes rejected points later is sampled again.
                if (!reordered[c] && h.size() >= min_points) {
                    members[c].resize(h.size());
                    for (size_t i = 0; i < h.size(); ++i) members[c][i] = sel[h[i]];
                    samples[c] = make_sample(frame, members[c], columns, gathered.data());
                    sampled[c] = 1;
                }
                return;
            }
        }
        // Reject the farthest proposers until both bounds hold; with a spread bound, then
        // the proposers whose velocity lies farther than S from the mean of those kept, and
        // again until all three hold (each round rejects at least one point).
        std::vector<std::pair<double, uint32_t>> order(h.size());
        for (size_t i = 0; i < h.size(); ++i) order[i] = {dist2(c, h[i]), h[i]};
        std::sort(order.begin(), order.end());
        size_t m = order.size();
        for (;;) {
            int exact_checks = 3;
            while (m > 0) {
                center = sum / double(m);
                if (glm::length(center - prev) <= step) {
                    // Every kept point lies within sqrt(d2) of the prediction, hence within
                    // sqrt(d2) + |center - prediction| of the centre.
                    const double rmax_c = rmax_at(center);
                    if (std::sqrt(order[m - 1].first) + glm::length(center - predicted[c]) <=
                        rmax_c)
                        break;
                    if (exact_checks-- > 0) {
                        double r2 = 0.0;
                        for (size_t i = 0; i < m; ++i) {
                            const dvec3 d = dvec3(frame.positions[sel[order[i].second]]) - center;
                            r2 = std::max(r2, glm::dot(d, d));
                        }
                        if (r2 <= rmax_c * rmax_c) break;
                    }
                }
                --m;
                sum -= dvec3(frame.positions[sel[order[m].second]]);
            }
            for (size_t i = m; i < order.size(); ++i) rejected[c].push_back(order[i].second);
            order.resize(m);
            if (!with_spread || m == 0) break;
            const auto [s2, mean] = velocity_spread2(order, [](const auto& e) { return e.second; });
            if (s2 <= spread2) break;
            // Kept in distance order, so that the positional trimming above stays valid.
            size_t kept = 0;
            for (size_t i = 0; i < m; ++i) {
                const dvec3 d = dvec3(frame.velocities[sel[order[i].second]]) - mean;
                if (glm::dot(d, d) <= spread2)
                    order[kept++] = order[i];
                else
                    rejected[c].push_back(order[i].second);
            }
            order.resize(kept);
            m = kept;
            sum = dvec3(0.0);
            for (size_t i = 0; i < m; ++i) sum += dvec3(frame.positions[sel[order[i].second]]);
        }
        h.resize(m);
        for (size_t i = 0; i < m; ++i) h[i] = order[i].second;
        reordered[c] = 1;
    };
    while (!dirty.empty()) {
        tbb::parallel_for(size_t(0), dirty.size(), [&](size_t i) { settle(dirty[i]); });
        std::vector<uint32_t> touched, moved, unbuilt;
        for (uint32_t c : dirty)
            for (uint32_t j : rejected[c]) {
                tried[j] = next_proposal(j);
                const uint32_t to = tried[j].cluster;
                if (to == UINT32_MAX) continue;
                moved.push_back(j);
                if (!built[to]) unbuilt.push_back(to);
            }
        if (!unbuilt.empty()) build(unbuilt);
        for (uint32_t j : moved) {
            const uint32_t to = tried[j].cluster;
            holdings[to].push_back(j);
            reordered[to] = 1;
            touched.push_back(to);
        }
        std::sort(touched.begin(), touched.end());
        touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
        dirty.swap(touched);
    }

    // 3. Survivors record a sample. A cluster left below rmin or min_points ends, or, with a
    //    grace period, keeps its id and whatever points it holds (or none) in a grace sample.
    const bool with_grace = m_params.grace > 0;
    const size_t sample_points = with_grace ? 1 : min_points;  // fewest members worth a sample
    std::vector<int32_t> labels(frame.size(), -1);
    std::vector<uint8_t> survives(n_live, 0);  // a full sample: within [rmin, rmax], min_points
    std::vector<uint8_t> has_sample(n_live, 0);
    tbb::parallel_for(size_t(0), n_live, [&](size_t c) {
        if (!settled[c]) {
            if (m_sums.count(c) < sample_points) return;
            samples[c] = m_sums.sample(c, frame.frame);
            has_sample[c] = 1;
            if (m_sums.count(c) >= min_points &&
                double(samples[c].radius) >= rmin_at(dvec3(samples[c].center)))
                survives[c] = 1;
            return;
        }
        std::vector<uint32_t>& h = holdings[c];
        if (reordered[c]) std::sort(h.begin(), h.end());
        if (h.size() < sample_points) return;
        if (!sampled[c] || reordered[c]) {
            members[c].resize(h.size());
            for (size_t i = 0; i < h.size(); ++i) members[c][i] = sel[h[i]];
            samples[c] = make_sample(frame, members[c], columns);
        }
        has_sample[c] = 1;
        if (h.size() >= min_points &&
            double(samples[c].radius) >= rmin_at(dvec3(samples[c].center)))
            survives[c] = 1;
    });
    // Kept: surviving, or in grace (then its held points stay its members).
    std::vector<uint8_t> kept(n_live, 0);
    for (size_t c = 0; c < n_live; ++c)
        kept[c] = survives[c] || (with_grace && m_live[c].grace_run < m_params.grace);
    std::vector<Live> live;
    std::vector<int> ended;
    std::vector<uint8_t> taken(sel.size(), 0);
    // A point is held by the cluster it proposed to last (a rejection moves it on), so the
    // labels are written in one pass in point order rather than scattered cluster by cluster.
    tbb::parallel_for(tbb::blocked_range<size_t>(0, sel.size(), 4096),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t j = r.begin(); j != r.end(); ++j) {
                              const uint32_t c = tried[j].cluster;
                              if (c == UINT32_MAX || !kept[c]) continue;
                              taken[j] = 1;
                              labels[sel[j]] = m_live[c].id;
                          }
                      });
    for (size_t c = 0; c < n_live; ++c) {
        const Live& old = m_live[c];
        ClusterTrack& track = m_tracks[size_t(old.id)];
        if (!kept[c]) {
            ended.push_back(old.id);
            if (with_grace)
                m_ended.push_back(
                    {old.id, track.death, old.center, dvec3(track.samples.back().velocity)});
            continue;
        }
        ClusterSample& s = samples[c];
        if (!has_sample[c]) {
            // In grace without points: advected by its velocity, the rest carried over.
            s = track.samples.back();
            s.frame = frame.frame;
            s.center = glm::vec3(predicted[c]);
            s.count = 0;
        }
        s.grace = !survives[c];
        s.cluster_velocity = glm::vec3((dvec3(s.center) - old.center) * m_fps);
        s.velocity =
            m_params.velocity == VelocityMode::Points ? s.point_velocity : s.cluster_velocity;
        track.samples.push_back(s);
        track.death = frame.frame;
        live.push_back({old.id, dvec3(s.center), dvec3(s.velocity), s.grace ? old.grace_run + 1 : 0,
                        dvec3(s.point_velocity)});
    }

    // 4. Leftover points are clustered spatially and born.
    std::vector<uint32_t> leftover;
    for (size_t j = 0; j < sel.size(); ++j)
        if (!taken[j]) leftover.push_back(sel[j]);
    const PointClusters born_clusters =
        cluster_spatially(frame.positions, frame.velocities, leftover, m_params,
                          kSpatialTilePoints, frame.frame);
    std::vector<ClusterSample> born_samples(born_clusters.size());
    tbb::parallel_for(size_t(0), born_clusters.size(), [&](size_t b) {
        const std::vector<uint32_t> m(born_clusters.begin(b), born_clusters.end(b));
        born_samples[b] = make_sample(frame, m, columns);
        ClusterSample& s = born_samples[b];
        s.cluster_velocity = glm::vec3(0.0f);
        s.velocity =
            m_params.velocity == VelocityMode::Points ? s.point_velocity : s.cluster_velocity;
    });
    // A cluster born where one ended within the grace window takes that one's id back.
    const std::vector<int> revives = with_grace ? match_revivals(born_samples, frame.frame)
                                                : std::vector<int>(born_samples.size(), -1);
    std::vector<int> born;
    for (size_t b = 0; b < born_clusters.size(); ++b) {
        int id = revives[b];
        if (id >= 0) {
            revive(m_tracks[size_t(id)], born_samples[b]);
            ended.erase(std::remove(ended.begin(), ended.end(), id), ended.end());
        } else {
            ClusterTrack t;
            t.id = int(m_tracks.size());
            t.birth = t.death = frame.frame;
            t.samples.push_back(born_samples[b]);
            id = t.id;
            born.push_back(t.id);
            m_tracks.push_back(std::move(t));
        }
        for (const uint32_t* p = born_clusters.begin(b); p != born_clusters.end(b); ++p)
            labels[*p] = id;
        const ClusterSample& s = m_tracks[size_t(id)].samples.back();
        live.push_back({id, dvec3(s.center), dvec3(s.velocity), 0, dvec3(s.point_velocity)});
    }

    // 5. Events against the previous and the current frame.
    if (frame.frame != m_first_frame) detect_splits(born);
    m_live.swap(live);
    detect_merges(ended);
    return labels;
}

std::vector<int> SpaceTimeClustering::match_revivals(const std::vector<ClusterSample>& newborns,
                                                     int frame) {
    std::vector<int> revives(newborns.size(), -1);
    // The window: an ended cluster leaves `grace` gap frames at most to fill.
    std::erase_if(m_ended, [&](const Ended& e) { return frame - e.death - 1 > m_params.grace; });
    if (m_ended.empty() || newborns.empty()) return revives;
    const double step = m_params.max_velocity / m_fps, rmax = m_params.max_radius();
    struct Pair {
        double d2;
        int id;
        size_t born;
        bool operator<(const Pair& o) const {
            return d2 < o.d2 || (d2 == o.d2 && (id < o.id || (id == o.id && born < o.born)));
        }
    };
    std::vector<Pair> pairs;
    for (const Ended& e : m_ended) {
        const int gap = frame - e.death;
        dvec3 d = e.velocity / m_fps;
        const double len = glm::length(d);
        if (len > step) d *= step / len;
        const dvec3 advected = e.center + d * double(gap);
        for (size_t b = 0; b < newborns.size(); ++b) {
            const dvec3 c(newborns[b].center);
            if (glm::length(c - e.center) > step * double(gap)) continue;  // vmax binds every step
            const double d2 = glm::dot(c - advected, c - advected);
            const double reach =
                m_params.screen ? rmax * m_params.world_per_unit(advected, frame) : rmax;
            if (d2 <= reach * reach) pairs.push_back({d2, e.id, b});
        }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<int> used_ids;
    for (const Pair& p : pairs) {
        if (revives[p.born] >= 0 ||
            std::find(used_ids.begin(), used_ids.end(), p.id) != used_ids.end())
            continue;
        revives[p.born] = p.id;
        used_ids.push_back(p.id);
    }
    std::erase_if(m_ended, [&](const Ended& e) {
        return std::find(used_ids.begin(), used_ids.end(), e.id) != used_ids.end();
    });
    return revives;
}

void SpaceTimeClustering::revive(ClusterTrack& track, ClusterSample newborn) {
    const ClusterSample last = track.samples.back();
    const int gap = newborn.frame - last.frame;
    MSTAMP_CHECK(gap >= 1);
    const glm::vec3 velocity = (newborn.center - last.center) * float(m_fps / double(gap));
    for (int j = 1; j < gap; ++j) {
        const float t = float(j) / float(gap);
        ClusterSample s = last;
        s.frame = last.frame + j;
        s.center = glm::mix(last.center, newborn.center, t);
        s.radius = glm::mix(last.radius, newborn.radius, t);
        s.point_velocity = glm::mix(last.point_velocity, newborn.point_velocity, t);
        const glm::vec3 n = glm::mix(last.normal, newborn.normal, t);
        const float len = glm::length(n);
        s.normal = len > 0.0f ? n / len : glm::vec3(0.0f);
        for (size_t f = 0; f < s.features.size() && f < newborn.features.size(); ++f)
            s.features[f] = glm::mix(last.features[f], newborn.features[f], t);
        s.count = 0;
        s.grace = true;
        s.cluster_velocity = velocity;
        s.velocity =
            m_params.velocity == VelocityMode::Points ? s.point_velocity : s.cluster_velocity;
        track.samples.push_back(std::move(s));
    }
    newborn.cluster_velocity = velocity;
    newborn.velocity = m_params.velocity == VelocityMode::Points ? newborn.point_velocity
                                                                 : newborn.cluster_velocity;
    track.samples.push_back(std::move(newborn));
    track.death = track.samples.back().frame;
    track.merge_into.reset();
}

int SpaceTimeClustering::nearest_live_within_a_step(const dvec3& p) const {
    int best = -1;
    double best_d = m_params.max_velocity / m_fps;
    for (const Live& l : m_live) {
        const double d = glm::length(l.center - p);
        if (d < best_d || (d == best_d && (best < 0 || l.id < best))) {
            best = l.id;
            best_d = d;
        }
    }
    return best;
}

void SpaceTimeClustering::detect_splits(const std::vector<int>& born) {
    // m_live still holds the clusters of the previous frame.
    for (int id : born) {
        const ClusterSample& s = m_tracks[size_t(id)].samples.front();
        const int from = nearest_live_within_a_step(dvec3(s.center) - dvec3(s.velocity) / m_fps);
        if (from >= 0) m_tracks[size_t(id)].split_from = from;
    }
}

void SpaceTimeClustering::detect_merges(const std::vector<int>& ended) {
    // m_live now holds the clusters of this frame; the ended ones died at the frame before.
    for (int id : ended) {
        const ClusterSample& s = m_tracks[size_t(id)].samples.back();
        const int into = nearest_live_within_a_step(dvec3(s.center) + dvec3(s.velocity) / m_fps);
        if (into >= 0) m_tracks[size_t(id)].merge_into = into;
    }
}

Tracks SpaceTimeClustering::finish() {
    Tracks tracks;
    tracks.fps = m_fps;
    tracks.first_frame = m_started ? m_first_frame : 0;
    tracks.last_frame = m_started ? m_last_frame : -1;
    tracks.params = m_params;
    tracks.feature_names = m_feature_names;
    for (ClusterTrack& t : m_tracks) compute_trajectory_curvature(t);
    if (m_params.screen)
        for (ClusterTrack& t : m_tracks)
            for (ClusterSample& s : t.samples) {
                const dvec3 c(s.center);
                s.depth = float(m_params.screen->depth(c, s.frame));
                s.screen_radius = float(double(s.radius) / m_params.screen->world_per_pixel(c, s.frame));
            }
    tracks.clusters = std::move(m_tracks);
    m_tracks.clear();
    m_live.clear();
    m_ended.clear();
    return tracks;
}

void compute_trajectory_curvature(ClusterTrack& track) {
    std::vector<ClusterSample>& s = track.samples;
    for (ClusterSample& x : s) x.trajectory_curvature = 0.0f;
    if (s.size() < 3) return;
    for (size_t i = 1; i + 1 < s.size(); ++i) {
        const dvec3 a(s[i - 1].center), b(s[i].center), c(s[i + 1].center);
        const double ab = glm::length(b - a), bc = glm::length(c - b), ca = glm::length(a - c);
        const double twice_area = glm::length(glm::cross(b - a, c - a));
        const double denom = ab * bc * ca;
        // Menger curvature: 4·area / (product of the sides) = 2·|cross| / product.
        s[i].trajectory_curvature = denom > 0.0 ? float(2.0 * twice_area / denom) : 0.0f;
    }
    s.front().trajectory_curvature = s[1].trajectory_curvature;
    s.back().trajectory_curvature = s[s.size() - 2].trajectory_curvature;
}

}  // namespace mstamp::core
