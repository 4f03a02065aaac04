// Reading and writing stamp sets as mstamp.stamps/1 JSON.
#pragma once

#include <string>

#include "stamps/stamp.h"

namespace mstamp::stamps {

/// The JSON text of `set`: one stamp per line, numbers in their shortest round-trip form,
/// so the same stamps always give the same bytes.
std::string encode_stamps(const StampSet& set);

/// Parses mstamp.stamps/1 JSON; errors name `where` and the JSON pointer
/// ("stamps.json: /frames/3/stamps/0/scale: must be an array of 3 numbers").
StampSet parse_stamps(const std::string& text, const std::string& where);

/// Writes `set` to `path` atomically (never a truncated file).
void write_stamps(const std::string& path, const StampSet& set);
/// Reads a stamps file; errors name the file.
StampSet read_stamps(const std::string& path);

}  // namespace mstamp::stamps
