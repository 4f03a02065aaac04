// The OpenVDB side of fluid surfacing, built as a module of its own (libmstamp_surfacing.so
// beside libmstamp_render.so) and loaded on the first surfacing by render/surfacing.cpp:
// OpenVDB's start-up relocations (some 69,000) would otherwise cost every command about 40 ms.
// Internal to render/.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "render/surfacing.h"

namespace mstamp::render {

/// What the module provides.
struct SurfacingBackend {
    /// The level set of `positions` (at least one, checked finite and within range) under
    /// `settings` (checked), meshed at its zero crossing: `vertices`, `triangles` (quads split
    /// in two, one winding for all) and the level set's active voxel count.
    void (*mesh)(const std::vector<glm::vec3>& positions, const SurfacingSettings& settings,
                 std::vector<glm::vec3>& vertices, std::vector<glm::uvec3>& triangles, size_t& active_voxels);
};

}  // namespace mstamp::render

/// The module's one entry point (looked up by name with dlsym).
extern "C" const mstamp::render::SurfacingBackend* mstamp_surfacing_backend();
