// Wavefront OBJ mesh reading, one file per frame.
#pragma once

#include <string>

#include "core/frame.h"

namespace mstamp::core {

/// Reads an OBJ mesh: `v x y z [w]` (a `v x y z r g b` colour becomes attributes `Cd.r Cd.g
/// Cd.b`), `vn`, `vt`, and `f` with `v`, `v/vt`, `v//vn` or `v/vt/vn` corners, 1-based or
/// negative (relative) indices; polygons are triangulated as fans. Normals are per vertex: the
/// normals a vertex's corners name are averaged; when only some vertices get one, the rest take
/// area-weighted face normals. Groups, materials, smoothing, lines and points are skipped;
/// a trailing backslash continues a line. Throws mstamp::Error "file:line: ..." on a malformed
/// line, an out-of-range index or an unknown statement.
Frame read_obj(const std::string& path);

/// Parses OBJ text already in memory; `where` names it in errors.
Frame parse_obj(const std::string& text, const std::string& where);

}  // namespace mstamp::core
