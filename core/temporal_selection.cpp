// Selection hysteresis: enter, exit and hold per point, followed by id across frames.
#include "core/temporal_selection.h"

#include <climits>
#include <string>

#include "core/error.h"

namespace mstamp::core {

namespace {

constexpr int32_t kNever = INT32_MIN / 2;  // far enough below any frame that f - kNever > hold
constexpr int64_t kDenseLimit = int64_t(1) << 26;  // ids below this index an array

}  // namespace

TemporalSelection::TemporalSelection(const HoldParams& params) : m_params(params) {
    if (params.hold < 0)
        throw Error("selection", "hold must be >= 0 frames, got " + std::to_string(params.hold));
}

TemporalSelection::State& TemporalSelection::state(int64_t key) {
    if (key >= 0 && key < kDenseLimit) {
        if (size_t(key) >= m_dense.size())
            m_dense.resize(size_t(key) + 1 + m_dense.size() / 2, State{kNever, kNever});
        return m_dense[size_t(key)];
    }
    return m_sparse.try_emplace(key, State{kNever, kNever}).first->second;
}

std::vector<uint8_t> TemporalSelection::apply(const Frame& frame, const std::vector<uint8_t>& enter,
                                              const std::vector<uint8_t>& exit) {
    const std::string where = "frame " + std::to_string(frame.frame);
    if (m_started && frame.frame != m_last_frame + 1)
        throw Error(where, "selection frames must follow each other, the previous one was " +
                               std::to_string(m_last_frame));
    if (enter.size() != frame.size())
        throw Error(where, "enter selection has " + std::to_string(enter.size()) +
                               " entries, frame has " + std::to_string(frame.size()) + " points");
    if (m_params.has_exit && exit.size() != frame.size())
        throw Error(where, "exit selection has " + std::to_string(exit.size()) +
                               " entries, frame has " + std::to_string(frame.size()) + " points");
    m_started = true;
    m_last_frame = frame.frame;
    const int32_t f = frame.frame;
    const bool ids = frame.has_ids();
    std::vector<uint8_t> selected(frame.size(), 0);
    for (size_t i = 0; i < frame.size(); ++i) {
        State& s = state(ids ? frame.ids[i] : int64_t(i));
        bool on = enter[i] != 0;
        if (on)
            s.last_enter = f;
        else if (s.last_selected == f - 1)
            on = (m_params.has_exit && exit[i]) || int64_t(f) - s.last_enter <= m_params.hold;
        if (on) s.last_selected = f;
        selected[i] = uint8_t(on);
    }
    return selected;
}

}  // namespace mstamp::core
