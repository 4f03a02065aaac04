// Per-cluster sums of a labelled frame: the means and radii a member-by-member pass gives,
// for any thread count.
#include "core/cluster/cluster_sums.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>

namespace mstamp {
namespace {

/// A frame of n points with velocities, normals and one feature column, and every third
/// point labelled with one of `clusters` clusters (the others unlabelled), in no order.
struct Labelled {
    core::Frame frame;
    std::vector<float> speed;
    std::vector<const float*> columns;
    std::vector<uint32_t> points, labels;

    Labelled(size_t n, size_t clusters) {
        uint64_t state = 12345;
        auto next = [&] {  // a fixed pseudo-random stream in [0, 1)
            state = state * 6364136223846793005ull + 1442695040888963407ull;
            return double(state >> 11) * (1.0 / 9007199254740992.0);
        };
        for (size_t i = 0; i < n; ++i) {
            frame.positions.push_back(glm::vec3(next() * 50, next() * 5, next()));
            frame.velocities.push_back(glm::vec3(next(), next() - 0.5, 2.0));
            frame.normals.push_back(glm::normalize(glm::vec3(next() + 0.1, 1.0, next())));
            speed.push_back(float(next() * 3));
        }
        columns = {speed.data()};
        for (size_t i = 0; i < n; ++i) {
            if (i % 3 == 0) continue;  // not selected
            points.push_back(uint32_t(i));
            labels.push_back(i % 7 == 0 ? UINT32_MAX : uint32_t(next() * double(clusters)));
        }
    }
};

TEST(ClusterSums, MeansAndRadiiAreThoseOfTheMembers) {
    // More points than one block holds, so several blocks are added up.
    const size_t clusters = 40;
    const Labelled d(60000, clusters);
    core::ClusterSums sums;
    sums.compute(d.frame, d.points, d.labels, clusters, d.columns);
    for (size_t c = 0; c < clusters; ++c) {
        std::vector<uint32_t> members;
        for (size_t j = 0; j < d.points.size(); ++j)
            if (d.labels[j] == c) members.push_back(d.points[j]);
        ASSERT_EQ(sums.count(c), members.size());
        ASSERT_FALSE(members.empty());
        glm::dvec3 center(0.0), velocity(0.0), normal(0.0);
        double speed = 0.0;
        for (uint32_t p : members) {
            center += glm::dvec3(d.frame.positions[p]);
            velocity += glm::dvec3(d.frame.velocities[p]);
            normal += glm::dvec3(d.frame.normals[p]);
            speed += double(d.speed[p]);
        }
        const double n = double(members.size());
        center /= n;
        double radius = 0.0;
        for (uint32_t p : members)
            radius = std::max(radius, glm::length(glm::dvec3(d.frame.positions[p]) - center));
        const core::ClusterSample s = sums.sample(c, 9);
        EXPECT_EQ(s.frame, 9);
        EXPECT_EQ(s.count, int(members.size()));
        EXPECT_NEAR(glm::length(glm::dvec3(s.center) - center), 0.0, 1e-5);
        EXPECT_NEAR(double(s.radius), radius, 1e-5);
        EXPECT_NEAR(std::sqrt(sums.radius2(c)), radius, 1e-9);
        EXPECT_NEAR(glm::length(glm::dvec3(s.point_velocity) - velocity / n), 0.0, 1e-6);
        EXPECT_NEAR(glm::length(glm::dvec3(s.normal) - glm::normalize(normal)), 0.0, 1e-6);
        ASSERT_EQ(s.features.size(), 1u);
        EXPECT_NEAR(double(s.features[0]), speed / n, 1e-6);
    }
}

TEST(ClusterSums, EmptyClustersAndNoNormals) {
    Labelled d(2000, 5);
    d.frame.normals.clear();
    for (uint32_t& l : d.labels)
        if (l == 3) l = 2;  // cluster 3 has no member
    core::ClusterSums sums;
    sums.compute(d.frame, d.points, d.labels, 5, d.columns);
    EXPECT_EQ(sums.count(3), 0u);
    EXPECT_GT(sums.count(2), 0u);
    EXPECT_EQ(sums.sample(2, 1).normal, glm::vec3(0.0f));
}

TEST(ClusterSums, SameBitsForAnyThreadCount) {
    const size_t clusters = 300;
    const Labelled d(90000, clusters);
    auto run = [&](int threads) {
        std::vector<core::ClusterSample> out;
        tbb::task_arena(threads).execute([&] {
            core::ClusterSums sums;
            sums.compute(d.frame, d.points, d.labels, clusters, d.columns);
            for (size_t c = 0; c < clusters; ++c) out.push_back(sums.sample(c, 1));
        });
        return out;
    };
    const std::vector<core::ClusterSample> one = run(1), two = run(2);
    ASSERT_EQ(one.size(), two.size());
    for (size_t c = 0; c < one.size(); ++c) {
        EXPECT_EQ(std::memcmp(&one[c].center, &two[c].center, sizeof(glm::vec3)), 0) << c;
        EXPECT_EQ(std::memcmp(&one[c].radius, &two[c].radius, sizeof(float)), 0) << c;
        EXPECT_EQ(std::memcmp(&one[c].point_velocity, &two[c].point_velocity, sizeof(glm::vec3)), 0)
            << c;
        EXPECT_EQ(one[c].features, two[c].features) << c;
    }
}

}  // namespace
}  // namespace mstamp
