// Selection that holds over time: hysteresis on per-point selection masks, frame by frame.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/frame.h"

namespace mstamp::core {

/// How a selection holds over time (scene `select: {enter, exit, hold}`, CLI `--select`,
/// `--select-exit`, `--hold`). Without an exit rule and with hold 0 a point is selected exactly
/// when the enter rule selects it, as a plain rule does.
struct HoldParams {
    bool has_exit = false;  ///< an exit mask is given each frame
    int hold = 0;           ///< frames a point stays selected after enter last held, >= 0

    bool is_plain() const { return !has_exit && hold == 0; }
};

/// Hysteresis on a per-point selection. A point is selected at frame f when the enter mask
/// selects it, or when it was selected at f−1 and either the exit mask selects it at f or
/// f − e ≤ hold, e being the last frame at which enter selected it. So a point enters on the
/// strict rule, stays while the looser exit rule holds, and a flicker of at most `hold` frames
/// never drops it.
///
/// Points are followed across frames by their id (particles) or their index (meshes and
/// frames without ids); a point missing from a frame is not selected there and re-enters only
/// by the enter rule. Frames must be fed in increasing order, one after the other. State is
/// one record per id seen (8 bytes; a dense array when ids are small, a hash map otherwise).
class TemporalSelection {
  public:
    explicit TemporalSelection(const HoldParams& params);

    /// The selection of `frame` from its enter mask and, when the params say so, its exit mask
    /// (one entry per point each). Throws mstamp::Error on a frame out of order or masks of the
    /// wrong size.
    std::vector<uint8_t> apply(const Frame& frame, const std::vector<uint8_t>& enter,
                               const std::vector<uint8_t>& exit);

  private:
    struct State {
        int32_t last_enter;     ///< last frame enter held
        int32_t last_selected;  ///< last frame the point was selected
    };
    State& state(int64_t key);

    HoldParams m_params;
    bool m_started = false;
    int m_last_frame = 0;
    std::vector<State> m_dense;                   ///< by id (or index) while keys are small
    std::unordered_map<int64_t, State> m_sparse;  ///< other keys
};

}  // namespace mstamp::core
