// Mesh memory accounting and vertex normals.
#include "core/mesh.h"

#include <glm/geometric.hpp>

namespace mstamp::core {

size_t Mesh::memory_bytes() const {
    return sizeof(Mesh) + positions.capacity() * sizeof(glm::vec3) +
           normals.capacity() * sizeof(glm::vec3) + tangents.capacity() * sizeof(glm::vec4) +
           uvs.capacity() * sizeof(glm::vec2) + colors.capacity() * sizeof(glm::vec4) +
           triangles.capacity() * sizeof(glm::uvec3) + parts.capacity() * sizeof(MeshPart);
}

std::vector<glm::vec3> vertex_normals(const std::vector<glm::vec3>& positions,
                                      const std::vector<glm::uvec3>& triangles) {
    std::vector<glm::vec3> n(positions.size(), glm::vec3(0.0f));
    for (const glm::uvec3& t : triangles) {
        // The cross product's length is twice the area: the sum is area weighted.
        const glm::vec3 c =
            glm::cross(positions[t.y] - positions[t.x], positions[t.z] - positions[t.x]);
        n[t.x] += c;
        n[t.y] += c;
        n[t.z] += c;
    }
    for (glm::vec3& v : n) {
        const float len = glm::length(v);
        v = len > 0.0f ? v / len : glm::vec3(0.0f, 1.0f, 0.0f);
    }
    return n;
}

}  // namespace mstamp::core
