// An animated glTF asset as a frame source: its animation evaluated per frame at the fps.
#pragma once

#include <memory>
#include <string>

#include "core/io/sequence.h"

namespace mstamp::core {

/// Opens `path` (.gltf/.glb) and evaluates animation `clip` (empty: the first; an asset without
/// animations gives its rest pose as one frame) at `fps`: frame f shows clip time (f-1)/fps for
/// frames 1..ceil(duration·fps)+1, the last clamped to the duration. Each frame is the default
/// scene's triangles in asset space, with normals. Throws mstamp::Error naming the file.
std::unique_ptr<FrameSource> open_gltf_source(const std::string& path, const std::string& clip,
                                              double fps);

/// Whether `path` names a glTF file by its extension (.gltf or .glb, any case).
bool is_gltf_path(const std::string& path);

}  // namespace mstamp::core
