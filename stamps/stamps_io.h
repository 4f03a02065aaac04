// Reading and writing stamp sets as mstamp.stamps/1 JSON.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "stamps/stamp.h"

namespace mstamp::stamps {

/// The JSON text of `set`: one stamp per line, numbers in their shortest round-trip form,
/// so the same stamps always give the same bytes.
std::string encode_stamps(const StampSet& set);

/// Parses mstamp.stamps/1 JSON, checking every value's type and range: ids and clusters
/// integers >= 0 and stamp ids unique within a frame, layer and brush non-empty names, finite
/// numbers (as floats for the transform), a unit orientation (|q| within 1e-3 of 1), scale > 0,
/// opacity in [0, 1], tint >= 0, no unknown key. Errors name `where` and the JSON pointer
/// ("stamps.json: /frames/3/stamps/0/opacity: must be in [0, 1]").
StampSet parse_stamps(const std::string& text, const std::string& where);

/// The brushes of each layer of a scene and the clips of each brush: layer → brush → clips.
using KnownBrushes = std::map<std::string, std::map<std::string, std::vector<std::string>>>;

/// Checks that every stamp of `set` names a layer of `known`, one of that layer's brushes and
/// (unless empty) one of that brush's clips; throws mstamp::Error at "where: /frames/F/stamps/S/…".
void check_stamp_names(const StampSet& set, const KnownBrushes& known, const std::string& where);

/// The parameter names a brush takes and its morph targets by index ("" for an unnamed one).
struct BrushShapeNames {
    std::vector<std::string> params;
    std::vector<std::string> morph_targets;
};
/// Layer → brush → its shape names.
using KnownShapes = std::map<std::string, std::map<std::string, BrushShapeNames>>;

/// Checks that every stamp's params name parameters of its brush and its morph weights targets
/// of it (by name, or "#INDEX" below the target count); throws mstamp::Error at
/// "where: /frames/F/stamps/S/params/NAME". Stamps of layers or brushes `known` lacks are
/// left to check_stamp_names.
void check_stamp_shapes(const StampSet& set, const KnownShapes& known, const std::string& where);

/// Writes `set` to `path` atomically (never a truncated file).
void write_stamps(const std::string& path, const StampSet& set);
/// Reads a stamps file; errors name the file.
StampSet read_stamps(const std::string& path);

}  // namespace mstamp::stamps
