// Shape deformers every brush takes: stretch, taper, twist and bend in the brush's own frame.
#pragma once

#include <glm/vec3.hpp>

#include "core/mesh.h"

namespace mstamp::stamps {

/// The axes a deformation works in: the brush's forward and up (unit, orthogonal), its pivot,
/// and the rest pose's extent [s0, s1] along forward (s = position · forward).
struct DeformFrame {
    glm::vec3 forward{0.0f, 0.0f, 1.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    glm::vec3 pivot{0.0f};
    double s0 = 0.0;
    double s1 = 0.0;
};

/// Deformer values of one pose. Applied in the fixed order stretch, taper, twist, bend; each
/// step measures s along forward and the two cross coordinates from the pivot's forward line,
/// and uses the extent left by the steps before it (stretch scales it about the pivot).
///   stretch k (> 0): s → sp + k·(s − sp), the cross coordinates × 1/√k (volume kept);
///   taper τ: the cross coordinates × 1 + τ·(s − s0)/(s1 − s0);
///   twist φ (radians): rotation about forward by φ·(s − s0)/(s1 − s0);
///   bend β (radians), in the plane of forward and b = up turned by `bend_axis` about forward
///   (right-handed): with κ = β/(s1 − s0), u = the coordinate along b, θ = κ·(s − sp):
///   s' = sp + (1/κ − u)·sin θ, u' = 1/κ − (1/κ − u)·cos θ; the third coordinate is kept.
struct Deformation {
    double stretch = 1.0;
    double taper = 0.0;
    double twist = 0.0;
    double bend = 0.0;
    double bend_axis = 0.0;

    /// True when every deformer is at its identity value (exactly).
    bool is_identity() const {
        return stretch == 1.0 && taper == 0.0 && twist == 0.0 && bend == 0.0;
    }
};

/// Deforms `mesh` in place: positions by the formulas above, normals by the cofactor of the
/// Jacobian (so they stay perpendicular to the deformed surface and keep facing outward),
/// tangents by the Jacobian; both renormalised. An identity deformation, or a frame with an
/// empty extent (s1 <= s0), leaves the mesh untouched bit for bit.
void deform(core::Mesh& mesh, const DeformFrame& frame, const Deformation& deformation);

}  // namespace mstamp::stamps
