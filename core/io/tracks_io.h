// Reading and writing cluster tracks as mstamp.tracks/1 JSON.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "core/tracks.h"

namespace mstamp::core {

/// The mstamp.tracks/1 text of `tracks` (DESIGN.md "Data and file formats", plus
/// `params.min_points` and each sample's `trajectory_curvature`). Numbers are written in their
/// shortest round-trip form, so equal tracks give equal bytes. Throws mstamp::Error naming the
/// cluster and frame when a value is not finite (JSON cannot hold it).
std::string encode_tracks(const Tracks& tracks);

/// encode_tracks's text in pieces, in order: `emit` gets each piece (and may take its text,
/// leaving any buffer), ending at a cluster's end once `piece_bytes` have gathered, the rest
/// last; with `piece_bytes` 0 the whole text at once. Throws as encode_tracks does, after the
/// pieces before the bad value.
void encode_tracks_in_pieces(const Tracks& tracks, size_t piece_bytes,
                             const std::function<void(std::string&)>& emit);

/// Writes encode_tracks(tracks) to `path` atomically: a value that cannot be written leaves
/// no file. Encoding and writing overlap (the writing on another thread).
void write_tracks(const std::string& path, const Tracks& tracks);

/// Parses mstamp.tracks/1 text; `where` names it in errors. Every key is checked: a missing,
/// mistyped, unknown or inconsistent value throws mstamp::Error located at
/// "where:/json/pointer" (e.g. "tracks.json:/clusters/3/samples/0/radius: must be >= 0").
Tracks parse_tracks(const std::string& text, const std::string& where);

/// Reads and parses a tracks file.
Tracks read_tracks(const std::string& path);

}  // namespace mstamp::core
