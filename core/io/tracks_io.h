// Reading and writing cluster tracks as mstamp.tracks/1 JSON.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "core/tracks.h"

namespace mstamp::core {

/// The mstamp.tracks/1 text of `tracks` (DESIGN.md "Data and file formats", plus
/// `params.min_points` and each sample's `trajectory_curvature`). Numbers are written in their
/// shortest round-trip form, so equal tracks give equal bytes. Throws mstamp::Error naming the
/// cluster and frame when a value is not finite (JSON cannot hold it).
std::string encode_tracks(const Tracks& tracks);

/// encode_tracks's text in pieces, in order: the head, runs of whole clusters (of about a
/// thousand samples, cut by sample count alone), the closing. Runs are encoded in parallel
/// (TBB); the pieces are the same for any thread count, and `emit` is called for one at a
/// time. Throws as encode_tracks does, for the first bad value in order, after emitting the
/// pieces before it.
void encode_tracks_in_pieces(const Tracks& tracks, const std::function<void(std::string_view)>& emit);

/// Writes encode_tracks(tracks) to `path` atomically: a value that cannot be written leaves
/// no file. Pieces are written as they are made, while later ones are encoded.
void write_tracks(const std::string& path, const Tracks& tracks);

/// Parses mstamp.tracks/1 text; `where` names it in errors. Every key is checked: a missing,
/// mistyped, unknown or inconsistent value throws mstamp::Error located at
/// "where:/json/pointer" (e.g. "tracks.json:/clusters/3/samples/0/radius: must be >= 0").
Tracks parse_tracks(const std::string& text, const std::string& where);

/// Reads and parses a tracks file.
Tracks read_tracks(const std::string& path);

}  // namespace mstamp::core
