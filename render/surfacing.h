// Fluid surfacing: particles rasterised into a narrow-band level set and meshed (OpenVDB).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "render/scene_desc.h"

namespace mstamp::render {

/// How particles become a surface. `particle_radius` and `voxel_size` are world units; a
/// particle must span at least 1.5 voxels (OpenVDB's rasteriser skips smaller spheres).
struct SurfacingSettings {
    /// Spheres: the union of one sphere per particle (ParticlesToLevelSet), bumpy where
    /// particles are sparse. Smooth: Zhu & Bridson's averaged spheres (2005), the distance at
    /// each voxel to a sphere of `particle_radius` around the kernel-weighted mean of the
    /// particles within `search_radius` (OpenVDB's rasterizeSmoothSpheres): neighbours blend
    /// into one surface, sheets stay sheets, a lone particle is still its sphere.
    enum class Method { Spheres, Smooth };
    Method method = Method::Spheres;
    float search_radius = 0;  ///< Smooth's kernel support and the spray filter's reach, world units (0: 2 × particle_radius)
    float particle_radius = 0.05f;
    float voxel_size = 0.02f;
    int smoothing_iterations = 0;  ///< Gaussian filter passes over the level set (0: none)
    float adaptivity = 0.0f;       ///< volumeToMesh adaptivity in [0, 1]: 0 is a uniform mesh
    float half_width_voxels = 3;   ///< narrow-band half width (>= 2)
    /// Spray: a particle with fewer than this many others within the search radius (0:
    /// 2 × particle_radius) is left out of the surface (0: every particle counts).
    int min_neighbours = 0;

    /// search_radius, or its default of 2 × particle_radius.
    float effective_search_radius() const { return search_radius > 0 ? search_radius : 2.0f * particle_radius; }
};

/// What a surfacing did.
struct SurfacingStats {
    size_t particles = 0;
    size_t spray = 0;  ///< particles left out as spray (min_neighbours)
    size_t active_voxels = 0;
    size_t triangles = 0;
    double seconds = 0;
};

/// The surface of the union of spheres of `settings.particle_radius` around `positions`, as a
/// triangle mesh with counter-clockwise outward faces and smooth unit vertex normals, material
/// `material`. Runs in parallel (TBB). No particles give an empty mesh. Throws mstamp::Error at
/// `where` for non-finite positions ("particle 12 position (nan, 0, 0) is not finite"), a radius
/// or voxel size that is not finite and > 0, a radius under 1.5 voxels, or bad settings.
MeshDesc surface_particles(const std::vector<glm::vec3>& positions, const SurfacingSettings& settings,
                           int material, const std::string& where, SurfacingStats* stats = nullptr);

}  // namespace mstamp::render
