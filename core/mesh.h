// A triangle mesh with shading channels: what a posed brush or a posed glTF asset is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

#include "core/mesh_geometry.h"

namespace mstamp::core {

/// A run of triangles sharing one material.
struct MeshPart {
    uint32_t first_triangle = 0;
    uint32_t triangle_count = 0;
    int material = -1;  ///< index into the owning asset's materials, -1 for the default material
};

/// An indexed triangle mesh. Optional channels are empty when absent, otherwise they hold one
/// entry per vertex. `parts` cover the triangles in order.
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;   ///< unit length
    std::vector<glm::vec4> tangents;  ///< xyz unit tangent, w the bitangent sign
    std::vector<glm::vec2> uvs;       ///< TEXCOORD_0
    std::vector<glm::vec4> colors;    ///< COLOR_0, linear RGBA
    std::vector<glm::uvec3> triangles;
    std::vector<MeshPart> parts;

    size_t vertex_count() const { return positions.size(); }
    /// Bytes held by the arrays (what a cache charges for keeping this mesh).
    size_t memory_bytes() const;
};

}  // namespace mstamp::core
