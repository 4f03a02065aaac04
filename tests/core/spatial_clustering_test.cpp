// Spatial clustering of one frame: radius bounds, isolated points, independent regions.
#include "core/spatial_clustering.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <numeric>
#include <set>

#include "tests/core/cluster_scenes.h"

namespace mstamp {
namespace {

core::ClusterParams params() {
    core::ClusterParams p;
    p.radius = 1.0;
    p.tolerance = 0.3;
    return p;
}

std::vector<uint32_t> all(size_t n) {
    std::vector<uint32_t> v(n);
    std::iota(v.begin(), v.end(), 0u);
    return v;
}

/// The radius of a member list recomputed from the positions.
double radius_of(const std::vector<glm::vec3>& pts, const uint32_t* b, const uint32_t* e) {
    glm::dvec3 c(0.0);
    for (const uint32_t* p = b; p != e; ++p) c += glm::dvec3(pts[*p]);
    c /= double(e - b);
    double r = 0.0;
    for (const uint32_t* p = b; p != e; ++p) r = std::max(r, glm::length(glm::dvec3(pts[*p]) - c));
    return r;
}

TEST(SpatialClustering, OneBlobIsOneCluster) {
    const std::vector<glm::vec3> pts = test::ball_offsets(400, 0.9, 1);
    const core::PointClusters c = core::cluster_spatially(pts, all(pts.size()), params());
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c.count(0), 400u);
}

TEST(SpatialClustering, EveryClusterRadiusLiesWithinBounds) {
    // A slab much larger than one cluster: many clusters, disjoint, each within [rmin, rmax].
    std::vector<glm::vec3> pts;
    for (int i = 0; i < 3000; ++i)
        pts.push_back(glm::vec3(float(10 * test::hash01(2, 3 * i)),
                                float(10 * test::hash01(2, 3 * i + 1)),
                                float(1.5 * test::hash01(2, 3 * i + 2))));
    const core::ClusterParams p = params();
    const core::PointClusters c = core::cluster_spatially(pts, all(pts.size()), p);
    EXPECT_GE(c.size(), 15u);
    std::set<uint32_t> seen;
    size_t clustered = 0;
    for (size_t k = 0; k < c.size(); ++k) {
        const double r = radius_of(pts, c.begin(k), c.end(k));
        EXPECT_GE(r, p.min_radius() - 1e-6);
        EXPECT_LE(r, p.max_radius() + 1e-6);
        for (const uint32_t* m = c.begin(k); m != c.end(k); ++m)
            EXPECT_TRUE(seen.insert(*m).second);
        EXPECT_TRUE(std::is_sorted(c.begin(k), c.end(k)));
        clustered += c.count(k);
    }
    // A dense slab leaves few points out.
    EXPECT_GT(clustered, pts.size() * 9 / 10);
}

TEST(SpatialClustering, IsolatedPointsStayUnclustered) {
    std::vector<glm::vec3> pts = test::ball_offsets(200, 0.9, 3);
    const core::ClusterParams p = params();
    for (int k = 0; k < 5; ++k)
        pts.push_back(glm::vec3(float(3.0 + 2.7 * k), 0.0f, 0.0f));  // > 2·rmax apart
    const core::PointClusters c = core::cluster_spatially(pts, all(pts.size()), p);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c.count(0), 200u);
    EXPECT_LT(*(c.end(0) - 1), 200u);
}

TEST(SpatialClustering, SmallGroupsNearEnoughJoinAndTooSmallOnesStayOut) {
    // Two half-size groups side by side make one valid cluster; a lone small group does not.
    std::vector<glm::vec3> pts;
    for (const glm::vec3& o : test::ball_offsets(50, 0.3, 4))
        pts.push_back(o + glm::vec3(-0.5f, 0, 0));
    for (const glm::vec3& o : test::ball_offsets(50, 0.3, 5))
        pts.push_back(o + glm::vec3(0.5f, 0, 0));
    for (const glm::vec3& o : test::ball_offsets(30, 0.3, 6))
        pts.push_back(o + glm::vec3(20, 0, 0));
    const core::PointClusters c = core::cluster_spatially(pts, all(pts.size()), params());
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c.count(0), 100u);
}

TEST(SpatialClustering, DistantRegionsClusterAsIfAlone) {
    // Clustering a region together with far-away ones gives the same clusters as alone.
    std::vector<glm::vec3> pts;
    for (int i = 0; i < 1500; ++i)
        pts.push_back(glm::vec3(float(5 * test::hash01(7, 3 * i)),
                                float(5 * test::hash01(7, 3 * i + 1)),
                                float(test::hash01(7, 3 * i + 2))));
    const size_t n = pts.size();
    const core::PointClusters alone = core::cluster_spatially(pts, all(n), params());
    for (size_t i = 0; i < n; ++i) pts.push_back(pts[i] + glm::vec3(100, 0, 0));
    core::PointClusters both;
    tbb::task_arena(2).execute(
        [&] { both = core::cluster_spatially(pts, all(pts.size()), params()); });
    ASSERT_EQ(both.size(), 2 * alone.size());
    for (size_t k = 0; k < alone.size(); ++k) {
        ASSERT_EQ(both.count(k), alone.count(k));
        EXPECT_TRUE(std::equal(alone.begin(k), alone.end(k), both.begin(k)));
        std::vector<uint32_t> shifted(alone.begin(k), alone.end(k));
        for (uint32_t& m : shifted) m += uint32_t(n);
        EXPECT_TRUE(std::equal(shifted.begin(), shifted.end(), both.begin(k + alone.size())));
    }
}

TEST(SpatialClustering, SubsetOfIndicesOnly) {
    const std::vector<glm::vec3> pts = test::ball_offsets(300, 0.9, 8);
    std::vector<uint32_t> odd;
    for (uint32_t i = 1; i < 300; i += 2) odd.push_back(i);
    const core::PointClusters c = core::cluster_spatially(pts, odd, params());
    ASSERT_EQ(c.size(), 1u);
    EXPECT_TRUE(std::equal(c.begin(0), c.end(0), odd.begin(), odd.end()));
    EXPECT_EQ(core::cluster_spatially(pts, {}, params()).size(), 0u);
}

}  // namespace
}  // namespace mstamp
