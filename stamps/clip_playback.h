// How a stamp plays a clip: scene frame → clip time for loop, once and ping-pong playback.
#pragma once

namespace mstamp::stamps {

/// Playback modes of `stamp:play(clip, {loop|once|pingpong = true})`.
enum class PlayMode { Once, Loop, PingPong };

/// Playback settings: the clip starts at scene frame `start_frame` (its time 0), runs
/// `speed` times as fast as real time and is shifted by `offset_seconds`.
struct Playback {
    PlayMode mode = PlayMode::Once;
    double speed = 1.0;
    double offset_seconds = 0.0;
    double start_frame = 0.0;
};

/// The clip time in seconds at scene `frame`, for a clip lasting `duration_seconds`:
/// Once clamps to [0, duration]; Loop wraps into [0, duration); PingPong runs forward then
/// backward. A zero-length clip always gives 0.
double clip_time_at(const Playback& playback, double frame, double fps, double duration_seconds);

}  // namespace mstamp::stamps
