// Differential geometry of triangle meshes: area-weighted vertex normals, cotangent mean curvature.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

namespace mstamp::core {

/// Unit vertex normals, each the normalised sum of its incident faces' normals weighted by face
/// area (counter-clockwise faces face outwards). Vertices on no face, or only on degenerate faces,
/// get a zero normal. Triangle indices must be in range.
std::vector<glm::vec3> vertex_normals(const std::vector<glm::vec3>& positions,
                                      const std::vector<glm::uvec3>& triangles);

/// Signed mean curvature per vertex (1/scene units) from the cotangent Laplacian over mixed
/// Voronoi areas (Meyer et al. 2003): H = -0.5 * dot(Laplace(x), n). Positive where the surface
/// bends away from its normal (a sphere of radius r with outward normals gives 1/r); projecting on
/// the normal keeps open boundaries of flat sheets at zero. `normals` are unit vertex normals
/// (as from vertex_normals). Isolated vertices get 0.
std::vector<float> mean_curvature(const std::vector<glm::vec3>& positions,
                                  const std::vector<glm::uvec3>& triangles,
                                  const std::vector<glm::vec3>& normals);

}  // namespace mstamp::core
