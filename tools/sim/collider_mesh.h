// Triangle meshes of the simulators' moving colliders, written beside the frames for rendering.
#pragma once

#include <vector>

#include "core/frame.h"
#include "tools/sim/colliders.h"

namespace mstamp::sim {

/// Whether any collider of the list moves (keys or attach).
bool has_moving_colliders(const std::vector<Collider>& colliders);

/// The moving colliders (spheres, capsules, boxes) posed at `time_seconds` as one closed mesh
/// with outward normals, numbered `frame`; static colliders are left out (they belong to the
/// shot's set). Spheres and capsules are tessellated finely enough for a close-up (24 sides).
core::Frame moving_collider_mesh(const std::vector<Collider>& colliders, double time_seconds,
                                 int frame);

}  // namespace mstamp::sim
