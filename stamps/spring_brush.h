// The procedural spring: a helix tube whose coils, stretch, bend and twist are parameters.
#pragma once

#include "stamps/brush.h"

namespace mstamp::stamps {

/// A closed helix tube along +Y, base at y = -0.8 at rest (radius about 0.87 with defaults).
/// Parameters, in key order: `coils` (turns, 1–40, step 1/4), `stretch` (height factor,
/// 0.1–4), `bend` (radians the axis turns over its length, toward +X, -π–π), `twist` (extra
/// radians of helix phase from base to top, -4π–4π).
class SpringBrush final : public Brush {
  public:
    SpringBrush();
    core::Mesh pose(const PoseKey& key) const override;

    /// The mesh for explicit parameter values (unquantised).
    static core::Mesh build(double coils, double stretch, double bend, double twist);
};

}  // namespace mstamp::stamps
