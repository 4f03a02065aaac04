// The uniform-grid neighbour search against brute force.
#include "tools/sim/neighbour_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <glm/geometric.hpp>
#include <random>

namespace mstamp::sim {
namespace {

TEST(NeighbourGrid, MatchesBruteForceIncludingPointsOutsideTheBox) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.1f, 1.1f);
    std::vector<glm::vec3> points(1500);
    for (glm::vec3& p : points) p = {u(rng), u(rng), 0.5f * u(rng)};
    const float radius = 0.09f;
    NeighbourGrid grid(glm::vec3(0.0f), glm::vec3(1.0f, 1.0f, 0.5f), radius);
    grid.build(points);
    ASSERT_EQ(grid.point_count(), points.size());
    size_t total = 0;
    for (size_t i = 0; i < points.size(); ++i) {
        std::vector<uint32_t> expected;
        for (size_t j = 0; j < points.size(); ++j) {
            const glm::vec3 d = points[i] - points[j];
            if (j != i && glm::dot(d, d) < radius * radius) expected.push_back(uint32_t(j));
        }
        std::vector<uint32_t> got(grid.begin(i), grid.end(i));
        std::sort(got.begin(), got.end());
        ASSERT_EQ(got, expected) << "point " << i;
        total += got.size();
    }
    EXPECT_GT(total, points.size());  // the test exercises real neighbourhoods
}

TEST(NeighbourGrid, RebuildsForMovingPoints) {
    NeighbourGrid grid(glm::vec3(0.0f), glm::vec3(1.0f), 0.1f);
    std::vector<glm::vec3> points = {{0.1f, 0.1f, 0.1f}, {0.15f, 0.1f, 0.1f}, {0.9f, 0.9f, 0.9f}};
    grid.build(points);
    EXPECT_EQ(grid.count(0), 1u);
    EXPECT_EQ(grid.count(2), 0u);
    points[2] = {0.12f, 0.12f, 0.1f};
    grid.build(points);
    EXPECT_EQ(grid.count(0), 2u);
    EXPECT_EQ(grid.count(2), 2u);
}

}  // namespace
}  // namespace mstamp::sim
