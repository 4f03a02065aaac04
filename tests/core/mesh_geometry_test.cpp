// Vertex normals and mean curvature against shapes whose answer is known analytically.
#include "core/mesh_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <map>

#include "tests/core/test_meshes.h"

namespace mstamp::core {
namespace {

TEST(MeshGeometry, SphereCurvatureIsOneOverRadius) {
    for (const float radius : {0.5f, 2.0f}) {
        const test::Mesh m = test::icosphere(radius, 3);
        const auto normals = vertex_normals(m.positions, m.triangles);
        const auto h = mean_curvature(m.positions, m.triangles, normals);
        ASSERT_EQ(h.size(), m.positions.size());
        for (size_t i = 0; i < h.size(); ++i)
            EXPECT_NEAR(h[i], 1.0f / radius, 0.02f / radius)
                << "vertex " << i << " radius " << radius;
    }
}

TEST(MeshGeometry, LatLongSphereCurvatureIsOneOverRadius) {
    const float radius = 3.0f;
    const test::Mesh m = test::uv_sphere(radius, 48, 24);
    const auto h =
        mean_curvature(m.positions, m.triangles, vertex_normals(m.positions, m.triangles));
    for (size_t i = 0; i < h.size(); ++i) EXPECT_NEAR(h[i], 1.0f / radius, 0.02f / radius) << i;
}

TEST(MeshGeometry, SphereNormalsPointOutwards) {
    const test::Mesh m = test::icosphere(1.5f, 2);
    const auto normals = vertex_normals(m.positions, m.triangles);
    for (size_t i = 0; i < normals.size(); ++i)
        EXPECT_GT(glm::dot(normals[i], glm::normalize(m.positions[i])), 0.999f) << i;
}

TEST(MeshGeometry, InvertedSphereHasNegativeCurvature) {
    test::Mesh m = test::icosphere(1.0f, 2);
    for (glm::uvec3& t : m.triangles) std::swap(t.y, t.z);
    const auto h =
        mean_curvature(m.positions, m.triangles, vertex_normals(m.positions, m.triangles));
    for (float v : h) EXPECT_NEAR(v, -1.0f, 0.02f);
}

TEST(MeshGeometry, CylinderCurvatureIsHalfOverRadius) {
    // A cylinder of radius r has principal curvatures 1/r and 0: mean curvature 1/(2r).
    const float r = 0.8f;
    const test::Mesh m = test::cylinder(r, 64, 12, 2.0f);
    const auto h =
        mean_curvature(m.positions, m.triangles, vertex_normals(m.positions, m.triangles));
    for (size_t i = 0; i < h.size(); ++i) {
        const float z = m.positions[i].z;
        if (z < 0.01f || z > 1.99f) continue;  // open rims: the Laplacian is one-sided there
        EXPECT_NEAR(h[i], 0.5f / r, 0.01f / r) << i;
    }
}

TEST(MeshGeometry, FlatSheetIsZeroIncludingItsBorder) {
    const test::Mesh m = test::grid(5, 4, 0.25f);
    const auto normals = vertex_normals(m.positions, m.triangles);
    const auto h = mean_curvature(m.positions, m.triangles, normals);
    for (size_t i = 0; i < h.size(); ++i) {
        EXPECT_NEAR(h[i], 0.0f, 1e-5f) << i;
        EXPECT_NEAR(normals[i].z, 1.0f, 1e-6f) << i;
    }
}

TEST(MeshGeometry, NormalsAreAreaWeighted) {
    // Two faces at the origin: one of area 2 facing +z, one of area 0.5 facing -y.
    const std::vector<glm::vec3> p = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {1, 0, 0}, {0, 0, 1}};
    const std::vector<glm::uvec3> t = {{0, 1, 2}, {0, 3, 4}};
    const auto n = vertex_normals(p, t);
    const glm::vec3 expected = glm::normalize(glm::vec3(0, -0.5f, 2.0f));
    EXPECT_NEAR(n[0].x, expected.x, 1e-6f);
    EXPECT_NEAR(n[0].y, expected.y, 1e-6f);
    EXPECT_NEAR(n[0].z, expected.z, 1e-6f);
    EXPECT_NEAR(n[1].z, 1.0f, 1e-6f);
    EXPECT_NEAR(n[3].y, -1.0f, 1e-6f);
}

TEST(MeshGeometry, IsolatedAndDegenerateVerticesGetZero) {
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {5, 5, 5}};
    const std::vector<glm::uvec3> t = {{0, 1, 2}};  // collinear: zero area
    const auto n = vertex_normals(p, t);
    const auto h = mean_curvature(p, t, n);
    for (size_t i = 0; i < p.size(); ++i) {
        EXPECT_EQ(n[i], glm::vec3(0.0f)) << i;
        EXPECT_EQ(h[i], 0.0f) << i;
    }
}

}  // namespace
}  // namespace mstamp::core
