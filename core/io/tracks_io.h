// Reading and writing cluster tracks as mstamp.tracks/1 JSON.
#pragma once

#include <string>

#include "core/tracks.h"

namespace mstamp::core {

/// The mstamp.tracks/1 text of `tracks` (DESIGN.md "Data and file formats", plus
/// `params.min_points` and each sample's `trajectory_curvature`). Numbers are written in their
/// shortest round-trip form, so equal tracks give equal bytes. Throws mstamp::Error naming the
/// cluster and frame when a value is not finite (JSON cannot hold it).
std::string encode_tracks(const Tracks& tracks);

/// Writes encode_tracks(tracks) to `path` atomically.
void write_tracks(const std::string& path, const Tracks& tracks);

/// Parses mstamp.tracks/1 text; `where` names it in errors. Every key is checked: a missing,
/// mistyped, unknown or inconsistent value throws mstamp::Error located at
/// "where:/json/pointer" (e.g. "tracks.json:/clusters/3/samples/0/radius: must be >= 0").
Tracks parse_tracks(const std::string& text, const std::string& where);

/// Reads and parses a tracks file.
Tracks read_tracks(const std::string& path);

}  // namespace mstamp::core
