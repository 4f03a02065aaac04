// Unidirectional path tracing with next-event estimation and multiple importance sampling.
#pragma once

#include <cstdint>

#include "render/math.h"
#include "render/sampler.h"
#include "render/scene.h"

namespace mstamp::render {

/// What one camera path returns: radiance and the first-hit AOVs.
struct PathResult {
    vec3 radiance{0.0f};
    float alpha = 0;          ///< 1 when the camera ray stopped on a surface
    bool has_hit = false;
    vec3 albedo{0.0f};
    vec3 normal{0.0f};
    float depth = 0;          ///< view-axis distance of the first hit
    int stamp_id = -1;
    int cluster_id = -1;
    int brush_id = -1;
    uint64_t rays = 0;        ///< closest-hit and shadow rays cast
};

/// Traces the path of the sampler's current sample through raster position `raster`.
/// Uses sampler dimensions 0–3 for the camera and a fixed block per bounce, so the result
/// depends only on (seed, pixel, sample). Radiance may be non-finite; the film rejects it.
PathResult trace_path(const Scene& scene, const vec2& raster, Sampler& sampler);

}  // namespace mstamp::render
