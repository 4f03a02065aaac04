// The OpenVDB side of reading .vdb points, built as a module of its own (libmstamp_vdb.so
// beside libmstamp_core.so) and loaded on first use by core/io/vdb_points.cpp: OpenVDB's
// start-up relocations (some 69,000) cost every command about 40 ms even when it reads no
// .vdb file. Internal to core/.
#pragma once

#include <string>
#include <vector>

#include "core/io/vdb_points.h"

namespace mstamp::core {

/// What the module provides: read_vdb_points and list_vdb_grids, as vdb_points.h describes.
struct VdbBackend {
    Frame (*read_points)(const std::string& path);
    std::vector<VdbGridSummary> (*list_grids)(const std::string& path);
};

}  // namespace mstamp::core

/// The module's one entry point (looked up by name with dlsym).
extern "C" const mstamp::core::VdbBackend* mstamp_vdb_backend();
