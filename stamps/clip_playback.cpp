// Clip time from scene frame for the three playback modes.
#include "stamps/clip_playback.h"

#include <algorithm>
#include <cmath>

namespace mstamp::stamps {

double clip_time_at(const Playback& playback, double frame, double fps, double duration_seconds) {
    if (!(duration_seconds > 0.0)) return 0.0;
    const double t = (frame - playback.start_frame) / fps * playback.speed + playback.offset_seconds;
    switch (playback.mode) {
        case PlayMode::Once:
            return std::clamp(t, 0.0, duration_seconds);
        case PlayMode::Loop: {
            double w = std::fmod(t, duration_seconds);
            if (w < 0.0) w += duration_seconds;
            return w >= duration_seconds ? 0.0 : w;
        }
        case PlayMode::PingPong: {
            const double period = 2.0 * duration_seconds;
            double w = std::fmod(t, period);
            if (w < 0.0) w += period;
            return w > duration_seconds ? period - w : w;
        }
    }
    return 0.0;
}

}  // namespace mstamp::stamps
