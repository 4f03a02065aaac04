// Reading one frame file of any supported format, chosen by extension.
#pragma once

#include <string>

#include "core/frame.h"

namespace mstamp::core {

/// Reads a .ply, .obj or .vdb file into a frame (frame number left 0). Throws mstamp::Error
/// naming the file for an unknown extension or malformed content. `reuse`: as read_ply's
/// (other formats let it go).
Frame read_frame_file(const std::string& path, Frame reuse = {});

/// Whether `path` has an extension `read_frame_file` understands.
bool is_frame_file(const std::string& path);

}  // namespace mstamp::core
