// Tessellating posed boxes, spheres and capsules into one mesh per frame.
#include "tools/sim/collider_mesh.h"

#include <cmath>
#include <glm/geometric.hpp>

#include "tools/sim/collider_motion.h"

namespace mstamp::sim {
namespace {

constexpr int kSides = 24;  // around a sphere or capsule
constexpr int kRings = 12;  // pole to pole (a capsule's cylinder adds one band)

void add_box(const Collider& c, core::Frame& out) {
    const glm::quat q = c.is_rotated ? c.rotation : glm::quat(1, 0, 0, 0);
    for (int axis = 0; axis < 3; ++axis)
        for (const float side : {-1.0f, 1.0f}) {
            glm::vec3 n(0.0f), u(0.0f), v(0.0f);
            n[axis] = side;
            u[(axis + 1) % 3] = c.half_size[(axis + 1) % 3];
            v[(axis + 2) % 3] = c.half_size[(axis + 2) % 3];
            if (side < 0) std::swap(u, v);
            const glm::vec3 mid = n * c.half_size[axis];
            const uint32_t base = uint32_t(out.positions.size());
            for (const glm::vec2 s :
                 {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
                out.positions.push_back(c.center + q * (mid + s.x * u + s.y * v));
                out.normals.push_back(q * n);
            }
            out.triangles.push_back({base, base + 1, base + 2});
            out.triangles.push_back({base, base + 2, base + 3});
        }
}

/// A sphere of `radius` around the segment centre ± half_length · axis (a capsule; a sphere
/// when half_length is 0): rings from the −axis pole to the +axis pole.
void add_rounded(const glm::vec3& center, const glm::vec3& axis, float half_length, float radius,
                 core::Frame& out) {
    const glm::vec3 helper = std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 e1 = glm::normalize(glm::cross(axis, helper)), e2 = glm::cross(axis, e1);
    const uint32_t base = uint32_t(out.positions.size());
    // Rings 0..kRings/2 on the lower cap, kRings/2+1..kRings+1 on the upper one.
    const int rings = kRings + 2;
    for (int i = 0; i < rings; ++i) {
        const bool upper = i > kRings / 2;
        const int k = upper ? i - 1 : i;
        const float phi = float(M_PI) * (float(k) / float(kRings) - 0.5f);  // −π/2 .. π/2
        const glm::vec3 mid = center + axis * (upper ? half_length : -half_length);
        for (int j = 0; j <= kSides; ++j) {
            const float th = 2.0f * float(M_PI) * float(j) / float(kSides);
            const glm::vec3 n =
                std::cos(phi) * (std::cos(th) * e1 + std::sin(th) * e2) + std::sin(phi) * axis;
            out.positions.push_back(mid + radius * n);
            out.normals.push_back(n);
        }
    }
    const uint32_t cols = uint32_t(kSides + 1);
    for (uint32_t i = 0; i + 1 < uint32_t(rings); ++i)
        for (uint32_t j = 0; j < uint32_t(kSides); ++j) {
            const uint32_t a = base + i * cols + j, b = a + 1, c = a + cols, d = c + 1;
            // Around (e1 → e2) × along the axis points outward.
            out.triangles.push_back({a, b, c});
            out.triangles.push_back({b, d, c});
        }
}

}  // namespace

bool has_moving_colliders(const std::vector<Collider>& colliders) {
    for (const Collider& c : colliders)
        if (c.motion) return true;
    return false;
}

core::Frame moving_collider_mesh(const std::vector<Collider>& colliders, double time_seconds,
                                 int frame) {
    core::Frame out;
    out.frame = frame;
    for (const Collider& rest : colliders) {
        if (!rest.motion) continue;
        const Collider c = pose_at(rest, time_seconds);
        switch (c.type) {
            case ColliderType::Box:
                add_box(c, out);
                break;
            case ColliderType::Sphere:
                add_rounded(c.center, glm::vec3(0, 1, 0), 0.0f, c.radius, out);
                break;
            case ColliderType::Capsule:
                add_rounded(c.center, c.normal, c.half_length, c.radius, out);
                break;
            case ColliderType::Plane:
            case ColliderType::Bump:
                break;  // never moving
        }
    }
    return out;
}

}  // namespace mstamp::sim
