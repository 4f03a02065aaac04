// Coherence figures of a stamp set: stamp lives, pops and the clips that play, per layer.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "stamps/stamp.h"

namespace mstamp::stamps {

/// A stamp pops when it appears (or disappears) inside the frame range at an opacity of at
/// least kPopOpacity and a size of at least kPopScale times its own median size, size being
/// the largest component of its scale: drawn suddenly, whatever clip it plays. Appearing on
/// the range's first frame or disappearing after its last is not a pop.
inline constexpr double kPopOpacity = 0.99;
inline constexpr double kPopScale = 0.5;

/// Per-layer figures of the stamps (`mstamp report`).
struct StampFigures {
    std::string layer;
    size_t stamps = 0;         ///< distinct stamp ids
    size_t stamp_frames = 0;   ///< stamp instances over all frames
    double life_median = 0.0;  ///< frames a stamp is drawn (median over stamps)
    size_t pops_in = 0, pops_out = 0;
    /// Stamp instances per clip name ("" = the rest pose), sorted by name.
    std::vector<std::pair<std::string, size_t>> clips;
    /// Per frame of the range (index 0 = first frame): stamps drawn, pops there.
    std::vector<int> drawn, pops;
    /// With brush radii: pairs of stamps of the layer closer than the sum of their bounding
    /// radii (largest scale component × the brush's radius), summed over frames, and per frame.
    size_t overlaps = 0;
    std::vector<int> overlaps_per_frame;
    bool has_overlaps = false;

    size_t popped() const { return pops_in + pops_out; }
    double overlaps_mean() const {
        return overlaps_per_frame.empty() ? 0.0 : double(overlaps) / double(overlaps_per_frame.size());
    }
};

/// Bounding radius of each brush, keyed "layer/brush" (for the overlap figure).
using BrushRadii = std::map<std::string, double>;

/// The figures of every layer of `set` over the frame range [first, last], layers in the
/// order they first appear; overlaps too when `radii` is given.
std::vector<StampFigures> stamp_figures(const StampSet& set, int first, int last, const BrushRadii* radii = nullptr);

}  // namespace mstamp::stamps
