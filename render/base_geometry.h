// The frame's base animation as render geometry: a mesh with smooth normals, particles as
// spheres, or particles surfaced into a fluid mesh.
#pragma once

#include <string>

#include "core/frame.h"
#include "render/scene_desc.h"
#include "render/surfacing.h"

namespace mstamp::render {

/// How the base animation is drawn.
enum class BaseMode { Hidden, Mesh, Spheres, Surface };

/// What base geometry needs besides the frame.
struct BaseDesc {
    BaseMode mode = BaseMode::Mesh;
    int material = 0;
    float sphere_radius = 0.02f;   ///< Spheres: radius of every particle
    SurfacingSettings surfacing;   ///< Surface
};

/// Adds the base geometry of `frame` to `scene` (meshes or spheres) and returns the surfacing
/// statistics (zero unless Surface). Mesh mode needs a mesh frame (triangles) and keeps its
/// normals when it has them, otherwise computes smooth area-weighted vertex normals. Throws
/// mstamp::Error at `where` ("water.0042.ply: ...") for a frame that does not fit the mode,
/// non-finite positions or a bad radius.
SurfacingStats add_base_geometry(const core::Frame& frame, const BaseDesc& base, const std::string& where,
                                 SceneDesc& scene);

}  // namespace mstamp::render
