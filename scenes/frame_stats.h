// Per-frame render figures kept beside each EXR (`NAME.####.render.json`), so reports can show
// a shot's cost per frame while the frames themselves stay byte-identical.
#pragma once

#include <optional>
#include <string>

#include "scenes/shot.h"

namespace mstamp::scenes {

/// The sidecar of a frame: its EXR path with `.exr` replaced by `.render.json`.
std::string frame_stats_path(const std::string& frame_path);

/// Writes what rendering `report`'s frame took (format mstamp.frame_stats/1: stamps, poses built,
/// reused and evicted, assembly/base/render seconds) to its sidecar, atomically.
void write_frame_stats(const FrameReport& report);

/// The figures of the frame at `frame_path` from its sidecar; nullopt when there is none.
/// Throws mstamp::Error naming the sidecar and the JSON pointer when it is malformed.
std::optional<FrameReport> read_frame_stats(const std::string& frame_path);

}  // namespace mstamp::scenes
