// Selection hysteresis: enter/exit rules and hold frames per point, followed by id.
#include "core/temporal_selection.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace mstamp {
namespace {

/// A frame of `n` points with the given ids (none when empty).
core::Frame frame_of(int f, size_t n, std::vector<int64_t> ids = {}) {
    core::Frame frame;
    frame.frame = f;
    frame.positions.assign(n, glm::vec3(0.0f));
    frame.ids = std::move(ids);
    return frame;
}

/// Feeds one point's enter/exit bits frame by frame and returns its selection per frame.
std::vector<int> run_one(const core::HoldParams& p, const std::vector<int>& enter,
                         const std::vector<int>& exit = {}) {
    core::TemporalSelection sel(p);
    std::vector<int> out;
    for (size_t f = 0; f < enter.size(); ++f) {
        const std::vector<uint8_t> e{uint8_t(enter[f])};
        const std::vector<uint8_t> x =
            exit.empty() ? std::vector<uint8_t>{} : std::vector<uint8_t>{uint8_t(exit[f])};
        out.push_back(sel.apply(frame_of(int(f) + 1, 1), e, x)[0]);
    }
    return out;
}

TEST(TemporalSelection, APlainRuleIsUnchanged) {
    const std::vector<int> enter = {0, 1, 0, 1, 1, 0};
    EXPECT_EQ(run_one({}, enter), enter);
}

TEST(TemporalSelection, APointStaysWhileTheLooserExitRuleHolds) {
    core::HoldParams p;
    p.has_exit = true;
    // A speed flickering around the enter threshold, always under the exit one until frame 6.
    const std::vector<int> enter = {0, 1, 0, 1, 0, 0, 0, 1};
    const std::vector<int> exit = {1, 1, 1, 1, 1, 0, 1, 1};
    EXPECT_EQ(run_one(p, enter, exit), (std::vector<int>{0, 1, 1, 1, 1, 0, 0, 1}));
}

TEST(TemporalSelection, HoldKeepsAPointForThatManyFramesAfterEnterLastHeld) {
    core::HoldParams p;
    p.hold = 2;
    const std::vector<int> enter = {1, 0, 0, 0, 1, 0, 1, 0, 0, 0};
    EXPECT_EQ(run_one(p, enter), (std::vector<int>{1, 1, 1, 0, 1, 1, 1, 1, 1, 0}));
}

TEST(TemporalSelection, ExitAndHoldTogetherKeepThePointWhileEitherHolds) {
    core::HoldParams p;
    p.has_exit = true;
    p.hold = 1;
    const std::vector<int> enter = {1, 0, 0, 0, 0, 0};
    const std::vector<int> exit = {1, 0, 1, 1, 0, 1};
    // Frame 2: held (one frame after enter); 3-4: exit; 5: neither, out; 6: exit alone cannot
    // re-enter.
    EXPECT_EQ(run_one(p, enter, exit), (std::vector<int>{1, 1, 1, 1, 0, 0}));
}

TEST(TemporalSelection, PointsAreFollowedByIdWhateverTheirOrder) {
    core::HoldParams p;
    p.hold = 3;
    core::TemporalSelection sel(p);
    // Frame 1: id 7 enters, id 9 does not. Frame 2: the order is swapped, nothing enters.
    EXPECT_EQ(sel.apply(frame_of(1, 2, {7, 9}), {1, 0}, {}), (std::vector<uint8_t>{1, 0}));
    EXPECT_EQ(sel.apply(frame_of(2, 2, {9, 7}), {0, 0}, {}), (std::vector<uint8_t>{0, 1}));
    // A large id (beyond the dense range) is followed too.
    EXPECT_EQ(sel.apply(frame_of(3, 3, {int64_t(1) << 40, 7, 9}), {1, 0, 0}, {}),
              (std::vector<uint8_t>{1, 1, 0}));
    EXPECT_EQ(sel.apply(frame_of(4, 2, {7, int64_t(1) << 40}), {0, 0}, {}),
              (std::vector<uint8_t>{1, 1}));
}

TEST(TemporalSelection, APointMissingForAFrameReentersOnlyByTheEnterRule) {
    core::HoldParams p;
    p.has_exit = true;
    p.hold = 5;
    core::TemporalSelection sel(p);
    EXPECT_EQ(sel.apply(frame_of(1, 1, {4}), {1}, {1}), (std::vector<uint8_t>{1}));
    EXPECT_EQ(sel.apply(frame_of(2, 1, {5}), {0}, {1}), (std::vector<uint8_t>{0}));  // id 4 is gone
    EXPECT_EQ(sel.apply(frame_of(3, 2, {4, 5}), {0, 0}, {1, 1}), (std::vector<uint8_t>{0, 0}));
}

TEST(TemporalSelection, RejectsFramesOutOfOrderMasksOfTheWrongSizeAndNegativeHold) {
    core::HoldParams p;
    p.has_exit = true;
    core::TemporalSelection sel(p);
    sel.apply(frame_of(1, 2), {1, 0}, {1, 1});
    EXPECT_THROW(sel.apply(frame_of(3, 2), {1, 0}, {1, 1}), Error);
    EXPECT_THROW(sel.apply(frame_of(2, 2), {1}, {1, 1}), Error);
    EXPECT_THROW(sel.apply(frame_of(2, 2), {1, 0}, {}), Error);
    core::HoldParams bad;
    bad.hold = -1;
    EXPECT_THROW(core::TemporalSelection{bad}, Error);
}

}  // namespace
}  // namespace mstamp
