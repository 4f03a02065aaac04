// Solid obstacles shared by the cloth and fluid simulators: planes, spheres, capsules, boxes and
// bumps, static or moving (keyed in the config or attached to a glTF node).
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <vector>

namespace mstamp::sim {

enum class ColliderType { Plane, Sphere, Box, Bump, Capsule };

struct ColliderMotion;

/// A solid obstacle described by a signed distance (negative inside). A `Bump` is a ridge on
/// the ground: a circular arc of the given height and width, extruded along `axis`; it is
/// stored as the infinite cylinder whose cap it is. A `Capsule` is the set of points within
/// `radius` of the segment center ± half_length · normal.
struct Collider {
    ColliderType type = ColliderType::Plane;
    glm::vec3 center{0.0f};  ///< plane point, sphere/box/capsule centre, bump cylinder axis point
    glm::vec3 normal{0, 1, 0};  ///< plane normal (unit); bump extrusion axis; capsule axis (unit)
    glm::vec3 half_size{0.0f};  ///< box half extents (in the box's own frame)
    float radius = 0.0f;        ///< sphere, capsule radius; bump cylinder radius
    float half_length = 0.0f;   ///< capsule: half the length of its segment
    float friction = 0.0f;      ///< Coulomb coefficient applied to contacts (0 = frictionless)
    /// Box: its frame (box-to-world rotation) when `is_rotated`; an unrotated box is axis-aligned.
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    bool is_rotated = false;
    /// How it moves; null for a static obstacle. The shape above is then its pose in the
    /// motion's own frame (keys: the shape as configured, moved by each key's centre and
    /// rotation; attach: in the glTF node's space).
    std::shared_ptr<const ColliderMotion> motion;

    /// Signed distance from `p` to the surface (negative inside) and the outward unit normal.
    float distance(const glm::vec3& p, glm::vec3& outward) const;
};

/// Makes a bump of `height` and chord `width` whose top lies above `base` (a point on the
/// ground, whose up direction is +y), extruded along `axis`.
Collider make_bump(const glm::vec3& base, float height, float width, const glm::vec3& axis);

/// A rigid placement: world = translation + rotation · local.
struct RigidPose {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};

    glm::vec3 apply(const glm::vec3& local) const { return translation + rotation * local; }
    glm::vec3 apply_inverse(const glm::vec3& world) const {
        return glm::conjugate(rotation) * (world - translation);
    }
};

/// A collider as it stands at the end of a solver step, with how its surface moved during it.
struct PosedCollider {
    Collider shape;           ///< the obstacle at the end of the step (world space)
    bool is_moving = false;   ///< false: `before` and `after` are unused
    RigidPose before, after;  ///< the moving frame at the start and the end of the step

    /// How far the solid's material point now at `p` moved during the step (0 when static).
    glm::vec3 surface_displacement(const glm::vec3& p) const {
        if (!is_moving) return glm::vec3(0.0f);
        return p - before.apply(after.apply_inverse(p));
    }
};

/// The colliders posed for a step from `t0` to `t1` seconds (a static collider is copied as
/// it is). Pure and deterministic: the same times give the same poses on every thread.
std::vector<PosedCollider> pose_colliders(const std::vector<Collider>& colliders, double t0,
                                          double t1);

/// Result of pushing a point out of the colliders.
struct Contact {
    bool is_touching = false;
    float friction = 0.0f;           ///< the largest friction of the colliders touched
    float depth = 0.0f;              ///< total distance the point was pushed out
    glm::vec3 normal{0.0f};          ///< normal of the last collider touched
    glm::vec3 surface_motion{0.0f};  ///< the step's displacement of the last collider touched, at p
};

/// Moves `p` to at least `thickness` outside every collider (in list order, one pass).
Contact push_out(const std::vector<PosedCollider>& colliders, float thickness, glm::vec3& p);

/// Position-based Coulomb friction (Macklin et al. 2014): removes the tangential part of the
/// displacement since `previous` relative to the touched surface's own displacement, up to
/// contact.friction × contact.depth.
void apply_friction(const Contact& contact, const glm::vec3& previous, glm::vec3& p);

/// Moves `p` to at least `thickness` outside every collider (in list order, one pass), then
/// applies position-based Coulomb friction to its displacement since `previous` relative to
/// the surface: the tangential part is removed up to friction × penetration depth.
Contact resolve_contacts(const std::vector<PosedCollider>& colliders, float thickness,
                         const glm::vec3& previous, glm::vec3& p);

}  // namespace mstamp::sim
