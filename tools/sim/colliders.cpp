// Signed distances of the simulators' obstacles, their posing per step and position-based
// contact resolution relative to the obstacles' surfaces.
#include "tools/sim/colliders.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "tools/sim/collider_motion.h"

namespace mstamp::sim {

float Collider::distance(const glm::vec3& p, glm::vec3& outward) const {
    switch (type) {
        case ColliderType::Plane:
            outward = normal;
            return glm::dot(p - center, normal);
        case ColliderType::Sphere: {
            const glm::vec3 d = p - center;
            const float len = glm::length(d);
            outward = len > 0.0f ? d / len : glm::vec3(0, 1, 0);
            return len - radius;
        }
        case ColliderType::Box: {
            if (is_rotated) {
                // The same distance in the box's frame, its normal turned back to world space.
                Collider local = *this;
                local.is_rotated = false;
                local.center = glm::vec3(0.0f);
                const float d = local.distance(glm::conjugate(rotation) * (p - center), outward);
                outward = rotation * outward;
                return d;
            }
            const glm::vec3 d = p - center;
            const glm::vec3 q = glm::abs(d) - half_size;
            const glm::vec3 outside = glm::max(q, glm::vec3(0.0f));
            const float out_len = glm::length(outside);
            if (out_len > 0.0f) {
                outward = glm::vec3(std::copysign(outside.x, d.x), std::copysign(outside.y, d.y),
                                    std::copysign(outside.z, d.z)) /
                          out_len;
                return out_len;
            }
            // Inside: the nearest face decides.
            int axis = 0;
            if (q.y > q[axis]) axis = 1;
            if (q.z > q[axis]) axis = 2;
            outward = glm::vec3(0.0f);
            outward[axis] = d[axis] < 0.0f ? -1.0f : 1.0f;
            return q[axis];
        }
        case ColliderType::Capsule: {
            const glm::vec3 d = p - center;
            const float along = std::clamp(glm::dot(d, normal), -half_length, half_length);
            const glm::vec3 radial = d - along * normal;
            const float len = glm::length(radial);
            if (len > 0.0f) {
                outward = radial / len;
            } else {
                // On the axis: any direction across it.
                outward = std::abs(normal.y) < 0.9f ? glm::normalize(glm::cross(normal, {0, 1, 0}))
                                                    : glm::normalize(glm::cross(normal, {1, 0, 0}));
            }
            return len - radius;
        }
        case ColliderType::Bump: {
            const glm::vec3 d = p - center;
            const glm::vec3 radial = d - glm::dot(d, normal) * normal;
            const float len = glm::length(radial);
            outward = len > 0.0f ? radial / len : glm::vec3(0, 1, 0);
            return len - radius;
        }
    }
    outward = glm::vec3(0, 1, 0);
    return 1.0f;
}

Collider make_bump(const glm::vec3& base, float height, float width, const glm::vec3& axis) {
    // A chord of `width` with sagitta `height` lies on a circle of radius (w²/4 + h²) / 2h.
    Collider c;
    c.type = ColliderType::Bump;
    c.radius = (0.25f * width * width + height * height) / (2.0f * height);
    c.center = base + glm::vec3(0, height - c.radius, 0);
    c.normal = glm::normalize(axis);
    return c;
}

std::vector<PosedCollider> pose_colliders(const std::vector<Collider>& colliders, double t0,
                                          double t1) {
    std::vector<PosedCollider> posed(colliders.size());
    for (size_t i = 0; i < colliders.size(); ++i) {
        const Collider& c = colliders[i];
        PosedCollider& p = posed[i];
        if (!c.motion) {
            p.shape = c;
            continue;
        }
        p.shape = pose_at(c, t1);
        p.is_moving = true;
        p.before = c.motion->frame_at(t0);
        p.after = c.motion->frame_at(t1);
    }
    return posed;
}

Contact push_out(const std::vector<PosedCollider>& colliders, float thickness, glm::vec3& p) {
    Contact contact;
    for (const PosedCollider& posed : colliders) {
        const Collider& c = posed.shape;
        glm::vec3 n;
        const float d = c.distance(p, n);
        if (d >= thickness) continue;
        const float depth = thickness - d;
        p += depth * n;
        contact.depth += depth;
        contact.is_touching = true;
        contact.friction = std::max(contact.friction, c.friction);
        contact.normal = n;
        contact.surface_motion = posed.surface_displacement(p);
    }
    return contact;
}

void apply_friction(const Contact& contact, const glm::vec3& previous, glm::vec3& p) {
    if (!contact.is_touching || contact.friction <= 0.0f) return;
    // Relative to the surface: a point carried along by a moving solid slides on it not at all.
    const glm::vec3 moved = p - previous - contact.surface_motion;
    const glm::vec3 tangential = moved - glm::dot(moved, contact.normal) * contact.normal;
    const float t_len = glm::length(tangential);
    const float limit = contact.friction * contact.depth;
    if (t_len > 0.0f) p -= tangential * std::min(1.0f, limit / t_len);
}

Contact resolve_contacts(const std::vector<PosedCollider>& colliders, float thickness,
                         const glm::vec3& previous, glm::vec3& p) {
    const Contact contact = push_out(colliders, thickness, p);
    apply_friction(contact, previous, p);
    return contact;
}

}  // namespace mstamp::sim
