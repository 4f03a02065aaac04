// Mesh memory accounting.
#include "core/mesh.h"

namespace mstamp::core {

size_t Mesh::memory_bytes() const {
    return sizeof(Mesh) + positions.capacity() * sizeof(glm::vec3) +
           normals.capacity() * sizeof(glm::vec3) + tangents.capacity() * sizeof(glm::vec4) +
           uvs.capacity() * sizeof(glm::vec2) + colors.capacity() * sizeof(glm::vec4) +
           triangles.capacity() * sizeof(glm::uvec3) + parts.capacity() * sizeof(MeshPart);
}

}  // namespace mstamp::core
