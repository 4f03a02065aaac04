// Spatial clustering of one frame: radius bounds, isolated points, independent regions, tiles.
#include "core/cluster/spatial_clustering.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <cstdint>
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

/// A random slab of `n` points, `x` by `y` by 1.5: one connected region.
std::vector<glm::vec3> slab(int n, double x, double y, uint64_t seed) {
    std::vector<glm::vec3> pts;
    for (int i = 0; i < n; ++i)
        pts.push_back(glm::vec3(float(x * test::hash01(seed, 3 * i)),
                                float(y * test::hash01(seed, 3 * i + 1)),
                                float(1.5 * test::hash01(seed, 3 * i + 2))));
    return pts;
}

bool same(const core::PointClusters& a, const core::PointClusters& b) {
    return a.members == b.members && a.offsets == b.offsets;
}

size_t clustered_points(const core::PointClusters& c) { return c.members.size(); }

constexpr size_t kTile = 2000;  // small tiles keep the test data small
constexpr size_t kUntiled = SIZE_MAX;

TEST(SpatialClustering, TiledRegionKeepsRadiusBoundsAndEachPointOnce) {
    const std::vector<glm::vec3> pts = slab(12000, 20, 10, 11);  // 8 tiles of 1,500
    const core::ClusterParams p = params();
    const core::PointClusters c = core::cluster_spatially(pts, all(pts.size()), p, kTile);
    ASSERT_GE(c.size(), 30u);
    std::vector<int> seen(pts.size(), 0);
    for (size_t k = 0; k < c.size(); ++k) {
        const double r = radius_of(pts, c.begin(k), c.end(k));
        EXPECT_GE(r, p.min_radius() - 1e-6);
        EXPECT_LE(r, p.max_radius() + 1e-6);
        EXPECT_TRUE(std::is_sorted(c.begin(k), c.end(k)));
        for (const uint32_t* m = c.begin(k); m != c.end(k); ++m) ++seen[*m];
    }
    EXPECT_EQ(*std::max_element(seen.begin(), seen.end()), 1);
}

TEST(SpatialClustering, TiledResultDoesNotDependOnThreadCount) {
    const std::vector<glm::vec3> pts = slab(12000, 20, 10, 12);
    core::PointClusters one, two;
    {
        tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
        one = core::cluster_spatially(pts, all(pts.size()), params(), kTile);
    }
    {
        tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
        two = core::cluster_spatially(pts, all(pts.size()), params(), kTile);
    }
    EXPECT_TRUE(same(one, two));
}

TEST(SpatialClustering, TiledQualityStaysCloseToUntiled) {
    // Eight tiles of about seven clusters each: most clusters touch a tile border, so a
    // border handling that loses points or fragments clusters shows here. Margins: cluster
    // count within 10% of the untiled greedy order, unclustered points at most 1% of all
    // above it, mean radius within 5%.
    const std::vector<glm::vec3> pts = slab(12000, 20, 10, 13);
    const core::ClusterParams p = params();
    const core::PointClusters tiled = core::cluster_spatially(pts, all(pts.size()), p, kTile);
    const core::PointClusters untiled = core::cluster_spatially(pts, all(pts.size()), p, kUntiled);
    EXPECT_FALSE(same(tiled, untiled));  // the tiled path did run
    EXPECT_NEAR(double(tiled.size()), double(untiled.size()), 0.10 * double(untiled.size()));
    const double n = double(pts.size());
    const double left_tiled = (n - double(clustered_points(tiled))) / n;
    const double left_untiled = (n - double(clustered_points(untiled))) / n;
    EXPECT_LE(left_tiled, left_untiled + 0.01);
    auto mean_radius = [&](const core::PointClusters& c) {
        double sum = 0.0;
        for (size_t k = 0; k < c.size(); ++k) sum += radius_of(pts, c.begin(k), c.end(k));
        return sum / double(c.size());
    };
    EXPECT_NEAR(mean_radius(tiled), mean_radius(untiled), 0.05 * mean_radius(untiled));
}

TEST(SpatialClustering, LeftoversAtTileBordersAreClusteredAfterTheTiles) {
    // Six small blobs in a row, one region: blobs 2k and 2k+1 lie close and make a cluster
    // together (neither is big enough alone). Tiles of 150 points cut between blobs 2 and 3,
    // so each tile leaves one blob out; the second pass joins them across the border, and
    // its cluster comes after the tiles' ones.
    std::vector<glm::vec3> pts;
    const float xs[6] = {0, 1, 3, 4, 6, 7};
    for (int b = 0; b < 6; ++b)
        for (const glm::vec3& o : test::ball_offsets(50, 0.3, 20 + uint64_t(b)))
            pts.push_back(o + glm::vec3(xs[b], 0, 0));
    const core::PointClusters untiled = core::cluster_spatially(pts, all(pts.size()), params());
    ASSERT_EQ(untiled.size(), 3u);
    const core::PointClusters c = core::cluster_spatially(pts, all(pts.size()), params(), 150);
    ASSERT_EQ(c.size(), 3u);
    auto blobs = [&](size_t k) {  // first and last member's blob
        return std::make_pair(*c.begin(k) / 50, *(c.end(k) - 1) / 50);
    };
    for (size_t k = 0; k < 3; ++k) EXPECT_EQ(c.count(k), 100u);
    EXPECT_EQ(blobs(0), std::make_pair(0u, 1u));  // lower tile
    EXPECT_EQ(blobs(1), std::make_pair(4u, 5u));  // upper tile
    EXPECT_EQ(blobs(2), std::make_pair(2u, 3u));  // across the border, second pass
}

TEST(SpatialClustering, RegionsAtOrBelowTheTileSizeAreUntouched) {
    // A small region first (smallest indices), then one far away above the tile size: the
    // small region's clusters are exactly those it gets alone and untiled, and come first.
    std::vector<glm::vec3> pts = slab(1500, 5, 5, 14);
    const size_t small = pts.size();
    const core::PointClusters alone = core::cluster_spatially(pts, all(small), params(), kUntiled);
    ASSERT_GE(alone.size(), 2u);
    EXPECT_TRUE(same(alone, core::cluster_spatially(pts, all(small), params(), small)));
    for (const glm::vec3& q : slab(6000, 20, 5, 15)) pts.push_back(q + glm::vec3(100, 0, 0));
    const core::PointClusters c = core::cluster_spatially(pts, all(pts.size()), params(), kTile);
    ASSERT_GT(c.size(), alone.size());
    for (size_t k = 0; k < alone.size(); ++k)
        EXPECT_TRUE(std::equal(alone.begin(k), alone.end(k), c.begin(k), c.end(k)));
    EXPECT_GE(*c.begin(alone.size()), small);
}

}  // namespace
}  // namespace mstamp
