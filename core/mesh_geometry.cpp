// Vertex normals and cotangent-Laplacian mean curvature.
#include "core/mesh_geometry.h"

#include <glm/geometric.hpp>

#include "core/error.h"

namespace mstamp::core {

std::vector<glm::vec3> vertex_normals(const std::vector<glm::vec3>& positions,
                                      const std::vector<glm::uvec3>& triangles) {
    std::vector<glm::vec3> normals(positions.size(), glm::vec3(0.0f));
    for (const glm::uvec3& t : triangles) {
        MSTAMP_CHECK(t.x < positions.size() && t.y < positions.size() && t.z < positions.size());
        // The cross product's length is twice the area: summing it weights by area.
        const glm::vec3 n =
            glm::cross(positions[t.y] - positions[t.x], positions[t.z] - positions[t.x]);
        normals[t.x] += n;
        normals[t.y] += n;
        normals[t.z] += n;
    }
    for (glm::vec3& n : normals) {
        const float len = glm::length(n);
        n = len > 0.0f ? n / len : glm::vec3(0.0f);
    }
    return normals;
}

std::vector<float> mean_curvature(const std::vector<glm::vec3>& positions,
                                  const std::vector<glm::uvec3>& triangles,
                                  const std::vector<glm::vec3>& normals) {
    const size_t n = positions.size();
    MSTAMP_CHECK(normals.size() == n);
    std::vector<glm::dvec3> laplace(n, glm::dvec3(0.0));
    std::vector<double> area(n, 0.0);
    for (const glm::uvec3& t : triangles) {
        const uint32_t idx[3] = {t.x, t.y, t.z};
        MSTAMP_CHECK(idx[0] < n && idx[1] < n && idx[2] < n);
        const glm::dvec3 p[3] = {glm::dvec3(positions[idx[0]]), glm::dvec3(positions[idx[1]]),
                                 glm::dvec3(positions[idx[2]])};
        const double twice_area = glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
        if (!(twice_area > 0.0)) continue;  // degenerate: no well-defined angles
        double cot[3];
        bool is_obtuse[3];
        for (int k = 0; k < 3; ++k) {
            // Angle at corner k, opposite the edge (k+1, k+2).
            const glm::dvec3 a = p[(k + 1) % 3] - p[k];
            const glm::dvec3 b = p[(k + 2) % 3] - p[k];
            cot[k] = glm::dot(a, b) / twice_area;
            is_obtuse[k] = glm::dot(a, b) < 0.0;
        }
        for (int k = 0; k < 3; ++k) {
            const int i = (k + 1) % 3, j = (k + 2) % 3;  // the edge opposite corner k
            const glm::dvec3 e = p[j] - p[i];
            laplace[idx[i]] += cot[k] * e;
            laplace[idx[j]] -= cot[k] * e;
        }
        const double tri_area = 0.5 * twice_area;
        const bool any_obtuse = is_obtuse[0] || is_obtuse[1] || is_obtuse[2];
        for (int k = 0; k < 3; ++k) {
            if (!any_obtuse) {
                // Voronoi area of corner k: the two edges at k weighted by their opposite
                // cotangents.
                const int i = (k + 1) % 3, j = (k + 2) % 3;
                const double e_ki = glm::dot(p[i] - p[k], p[i] - p[k]);
                const double e_kj = glm::dot(p[j] - p[k], p[j] - p[k]);
                area[idx[k]] += (e_ki * cot[j] + e_kj * cot[i]) / 8.0;
            } else {
                area[idx[k]] += is_obtuse[k] ? tri_area / 2.0 : tri_area / 4.0;
            }
        }
    }
    std::vector<float> curvature(n, 0.0f);
    for (size_t v = 0; v < n; ++v) {
        if (!(area[v] > 0.0)) continue;
        // Laplace(x) = sum / (2A) = -2 H n.
        const glm::dvec3 lap = laplace[v] / (2.0 * area[v]);
        curvature[v] = float(-0.5 * glm::dot(lap, glm::dvec3(normals[v])));
    }
    return curvature;
}

}  // namespace mstamp::core
