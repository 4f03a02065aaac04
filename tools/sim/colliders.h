// Solid obstacles shared by the cloth and fluid simulators: planes, spheres, boxes and bumps.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

namespace mstamp::sim {

enum class ColliderType { Plane, Sphere, Box, Bump };

/// A solid obstacle described by a signed distance (negative inside). A `Bump` is a ridge on
/// the ground: a circular arc of the given height and width, extruded along `axis`; it is
/// stored as the infinite cylinder whose cap it is.
struct Collider {
    ColliderType type = ColliderType::Plane;
    glm::vec3 center{0.0f};     ///< plane point, sphere/box centre, bump cylinder axis point
    glm::vec3 normal{0, 1, 0};  ///< plane normal (unit); bump extrusion axis (unit)
    glm::vec3 half_size{0.0f};  ///< box half extents
    float radius = 0.0f;        ///< sphere radius; bump cylinder radius
    float friction = 0.0f;      ///< Coulomb coefficient applied to contacts (0 = frictionless)

    /// Signed distance from `p` to the surface (negative inside) and the outward unit normal.
    float distance(const glm::vec3& p, glm::vec3& outward) const;
};

/// Makes a bump of `height` and chord `width` whose top lies above `base` (a point on the
/// ground, whose up direction is +y), extruded along `axis`.
Collider make_bump(const glm::vec3& base, float height, float width, const glm::vec3& axis);

/// Result of pushing a point out of the colliders.
struct Contact {
    bool is_touching = false;
    float friction = 0.0f;   ///< the largest friction of the colliders touched
    float depth = 0.0f;      ///< total distance the point was pushed out
    glm::vec3 normal{0.0f};  ///< normal of the last collider touched
};

/// Moves `p` to at least `thickness` outside every collider (in list order, one pass).
Contact push_out(const std::vector<Collider>& colliders, float thickness, glm::vec3& p);

/// Position-based Coulomb friction (Macklin et al. 2014): removes the tangential part of the
/// displacement since `previous`, up to contact.friction × contact.depth.
void apply_friction(const Contact& contact, const glm::vec3& previous, glm::vec3& p);

/// Moves `p` to at least `thickness` outside every collider (in list order, one pass), then
/// applies position-based Coulomb friction to its displacement since `previous`: the
/// tangential part is removed up to friction × penetration depth.
Contact resolve_contacts(const std::vector<Collider>& colliders, float thickness,
                         const glm::vec3& previous, glm::vec3& p);

}  // namespace mstamp::sim
