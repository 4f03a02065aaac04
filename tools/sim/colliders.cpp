// Signed distances of the simulators' obstacles and position-based contact resolution.
#include "tools/sim/colliders.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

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

Contact push_out(const std::vector<Collider>& colliders, float thickness, glm::vec3& p) {
    Contact contact;
    for (const Collider& c : colliders) {
        glm::vec3 n;
        const float d = c.distance(p, n);
        if (d >= thickness) continue;
        const float depth = thickness - d;
        p += depth * n;
        contact.depth += depth;
        contact.is_touching = true;
        contact.friction = std::max(contact.friction, c.friction);
        contact.normal = n;
    }
    return contact;
}

void apply_friction(const Contact& contact, const glm::vec3& previous, glm::vec3& p) {
    if (!contact.is_touching || contact.friction <= 0.0f) return;
    const glm::vec3 moved = p - previous;
    const glm::vec3 tangential = moved - glm::dot(moved, contact.normal) * contact.normal;
    const float t_len = glm::length(tangential);
    const float limit = contact.friction * contact.depth;
    if (t_len > 0.0f) p -= tangential * std::min(1.0f, limit / t_len);
}

Contact resolve_contacts(const std::vector<Collider>& colliders, float thickness,
                         const glm::vec3& previous, glm::vec3& p) {
    const Contact contact = push_out(colliders, thickness, p);
    apply_friction(contact, previous, p);
    return contact;
}

}  // namespace mstamp::sim
