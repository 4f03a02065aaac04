// Motion blur transforms: scale-rotate-translate decomposition and its interpolation over the
// shutter (what Embree's quaternion instance motion does).
#pragma once

#include <string>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include "render/math.h"

namespace mstamp::render {

/// A transform translation · rotation · scale (scale applied first).
struct TrsTransform {
    vec3 scale{1.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    vec3 translation{0.0f};
};

/// The TRS form of `m`; throws mstamp::Error at `where` when `m` is not one (projective, or
/// skewed: columns not orthogonal). A mirroring transform gets a negative x scale.
TrsTransform decompose_trs(const glm::mat4& m, const std::string& where);

/// Scale and translation interpolated linearly, rotation along the shortest arc (slerp), at
/// `t` in [0, 1]; `b.rotation` is taken in the hemisphere of `a.rotation`.
glm::mat4 interpolate_trs(const TrsTransform& a, const TrsTransform& b, float t);

/// `b` with its rotation quaternion turned into the hemisphere of `a`'s (same rotation), so
/// that interpolation between them takes the shortest arc.
TrsTransform same_hemisphere(const TrsTransform& a, TrsTransform b);

}  // namespace mstamp::render
