// The procedural spring: a helix tube whose coils, stretch, bend and twist are parameters.
#pragma once

#include "stamps/brush.h"

namespace mstamp::stamps {

/// A closed helix tube along +Y, base at y = -0.8 at rest (radius about 0.87 with defaults).
/// Parameters, in key order: `coils` (turns, 1–40, step 1/4), `stretch` (height factor,
/// 0.1–4), `bend` (radians the axis turns over its length, toward +X, -π–π), `twist` (extra
/// radians of helix phase from base to top, -4π–4π), `taper` (the coil radius × 1 + taper·t
/// from base t = 0 to top t = 1, -1–4, step 1/64) and `bend_axis` (the bend's plane turned
/// about the spring's axis +Y, right-handed: +X goes to (cos a, 0, −sin a); step π/32). These
/// are the deformers' names with the spring's own axis as forward: every step 1/64 but
/// bend_axis.
class SpringBrush final : public Brush {
  public:
    SpringBrush();
    core::Mesh pose_shape(const PoseKey& key) const override;

    /// The mesh for explicit parameter values (unquantised).
    static core::Mesh build(double coils, double stretch, double bend, double twist,
                            double taper = 0.0, double bend_axis = 0.0);
};

}  // namespace mstamp::stamps
