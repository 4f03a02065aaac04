// Keyed and glTF-attached collider motion: interpolation, node frames and speed bounds.
#include "tools/sim/collider_motion.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/io/gltf_pose.h"

namespace mstamp::sim {

RigidPose ColliderMotion::frame_at(double time_seconds) const {
    RigidPose pose;
    if (poser) {
        const core::GltfAnimation& anim = poser->asset().animations[size_t(animation)];
        core::Playback playback;
        playback.mode = is_looping ? core::PlayMode::Loop : core::PlayMode::Once;
        const double t =
            core::clip_time(time_seconds + clip_offset_seconds, double(anim.duration), playback);
        const glm::mat4 world = poser->node_pose(animation, t).world[size_t(node)];
        pose.translation = glm::vec3(world[3]);
        // The rotation of the node's frame, its scale divided out.
        const glm::mat3 r(glm::normalize(glm::vec3(world[0])), glm::normalize(glm::vec3(world[1])),
                          glm::normalize(glm::vec3(world[2])));
        pose.rotation = glm::normalize(glm::quat_cast(r));
        return pose;
    }
    MSTAMP_CHECK(!keys.empty());
    if (time_seconds <= keys.front().time_seconds || keys.size() == 1) {
        pose.translation = keys.front().center;
        pose.rotation = keys.front().rotation;
        return pose;
    }
    if (time_seconds >= keys.back().time_seconds) {
        pose.translation = keys.back().center;
        pose.rotation = keys.back().rotation;
        return pose;
    }
    size_t k = 1;
    while (keys[k].time_seconds < time_seconds) ++k;
    const ColliderKey& a = keys[k - 1];
    const ColliderKey& b = keys[k];
    double s = (time_seconds - a.time_seconds) / (b.time_seconds - a.time_seconds);
    if (interpolation == KeyInterpolation::Smooth) s = s * s * (3.0 - 2.0 * s);
    const float sf = float(s);
    pose.translation = glm::mix(a.center, b.center, sf);
    pose.rotation = glm::normalize(glm::slerp(a.rotation, b.rotation, sf));
    return pose;
}

float ColliderMotion::max_speed(float reach) const {
    auto step_speed = [reach](const RigidPose& p, const RigidPose& q, double dt) {
        const float angle =
            2.0f * std::acos(std::min(1.0f, std::abs(glm::dot(p.rotation, q.rotation))));
        return float((double(glm::length(q.translation - p.translation)) + double(angle * reach)) /
                     dt);
    };
    float fastest = 0.0f;
    if (poser) {
        const double duration = double(poser->asset().animations[size_t(animation)].duration);
        const double dt = 1.0 / 240.0;
        RigidPose prev = frame_at(-clip_offset_seconds);
        for (double t = dt; t <= duration + dt; t += dt) {
            const RigidPose now = frame_at(t - clip_offset_seconds);
            fastest = std::max(fastest, step_speed(prev, now, dt));
            prev = now;
        }
        return fastest;
    }
    for (size_t k = 1; k < keys.size(); ++k) {
        RigidPose a{keys[k - 1].center, keys[k - 1].rotation}, b{keys[k].center, keys[k].rotation};
        fastest =
            std::max(fastest, step_speed(a, b, keys[k].time_seconds - keys[k - 1].time_seconds));
    }
    // Smoothstep peaks at 1.5 times the interval's mean speed.
    return interpolation == KeyInterpolation::Smooth ? 1.5f * fastest : fastest;
}

Collider pose_at(const Collider& collider, double time_seconds) {
    if (!collider.motion) return collider;
    const RigidPose frame = collider.motion->frame_at(time_seconds);
    Collider c = collider;
    c.center = frame.apply(collider.center);
    c.rotation = frame.rotation * collider.rotation;
    if (c.type == ColliderType::Box) c.is_rotated = true;
    if (c.type == ColliderType::Capsule)
        c.normal = glm::normalize(frame.rotation * collider.normal);
    return c;
}

}  // namespace mstamp::sim
