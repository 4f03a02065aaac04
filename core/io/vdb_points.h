// Reading OpenVDB point grids (PointDataGrid, e.g. written by Houdini) into frames.
#pragma once

#include <string>
#include <vector>

#include "core/frame.h"

namespace mstamp::core {

/// Reads the first PointDataGrid of a .vdb file (in file order) into a frame: `P` (world space,
/// any position codec) becomes positions, `v` velocities (units/s), `N` normals, an integer `id`
/// ids; every other scalar attribute (float, double, half-encoded, bool, any integer) becomes a
/// float attribute under its own name, and every other 3-vector attribute three attributes
/// `name.x name.y name.z`. Groups, strings, matrices and array attributes are skipped. Points
/// come leaf by leaf in the tree's order, which is deterministic for a given file. Throws
/// mstamp::Error naming the file when it cannot be read or holds no PointDataGrid.
Frame read_vdb_points(const std::string& path);

/// One grid of a .vdb file as its header describes it.
struct VdbGridSummary {
    std::string name;
    std::string value_type;  ///< OpenVDB value type name, e.g. "float", "vec3s", "ptdataidx32"
    bool is_points = false;  ///< a PointDataGrid
};

/// The grids a .vdb file holds. Reads the whole file (OpenVDB's metadata-only path is not
/// safe on truncated files); throws mstamp::Error naming the file like read_vdb_points.
std::vector<VdbGridSummary> list_vdb_grids(const std::string& path);

}  // namespace mstamp::core
