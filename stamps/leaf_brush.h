// The procedural petal and leaf: a flat blade along +Z that curls upward by a parameter.
#pragma once

#include "stamps/brush.h"

namespace mstamp::stamps {

/// A double-sided blade of length 2 from z = -1 (base) to z = +1 (tip) in the XZ plane, facing
/// +Y. A petal is widest near its tip, a leaf in its middle. Parameter `curl` (radians, -2π–2π,
/// step 1/64) rolls the blade toward +Y along its length, as a circular arc from the base.
class LeafBrush final : public Brush {
  public:
    enum class Shape { Petal, Leaf };
    explicit LeafBrush(Shape shape);
    core::Mesh pose_shape(const PoseKey& key) const override;

    /// The mesh for an explicit curl (unquantised).
    static core::Mesh build(Shape shape, double curl);

  private:
    Shape m_shape;
};

}  // namespace mstamp::stamps
