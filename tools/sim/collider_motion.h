// How a moving collider moves: keys interpolated over time, or a node of an animated glTF asset.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tools/sim/colliders.h"

namespace mstamp::core {
class GltfPoser;
}

namespace mstamp::sim {

/// A key of a keyed collider: where its centre is and how it is turned at `time_seconds`.
struct ColliderKey {
    double time_seconds = 0.0;
    glm::vec3 center{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  ///< applied to the shape as configured
};

/// Between two keys: `Linear` moves at constant speed (the velocity jumps at each key);
/// `Smooth` eases each interval by smoothstep (the collider stops at every key).
enum class KeyInterpolation { Linear, Smooth };

/// The motion of a collider: a frame (translation and rotation, no scale) as a function of
/// time. Either keyed — the collider's shape is stored about the origin and placed by the
/// interpolated keys, held before the first and after the last — or attached to glTF node
/// `node` of `poser`'s asset playing clip `animation`: the shape is in the node's space and
/// follows the node's world transform (its scale ignored), in asset space = world space.
struct ColliderMotion {
    std::vector<ColliderKey> keys;  ///< sorted by time, at least one (keyed motion)
    KeyInterpolation interpolation = KeyInterpolation::Linear;

    std::shared_ptr<const core::GltfPoser> poser;  ///< set for an attached motion
    int animation = -1;
    int node = -1;
    bool is_looping = true;  ///< attached: the clip loops, otherwise it holds its last pose
    double clip_offset_seconds = 0.0;

    /// The frame at `time_seconds`.
    RigidPose frame_at(double time_seconds) const;
    /// An upper bound on the speed of any point within `reach` of the frame's origin, from the
    /// keys (or from sampling the clip at 240 Hz), for the default instability threshold.
    float max_speed(float reach) const;
};

/// The collider placed by its motion's frame at `time_seconds` (a static one as it is).
Collider pose_at(const Collider& collider, double time_seconds);

}  // namespace mstamp::sim
