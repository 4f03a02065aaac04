// Running a demo simulation to a PLY sequence on disk.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "tools/sim/sim_config.h"

namespace mstamp::sim {

/// Where and how a run writes its frames.
struct RunOptions {
    std::string out_dir;                      ///< created when missing
    std::function<void(int frame)> on_frame;  ///< called after each frame is written
};

/// What a finished run produced.
struct RunSummary {
    std::string pattern;  ///< e.g. "out/cloth.####.ply"
    int frames = 0;
    size_t points = 0;      ///< points in the last frame
    size_t max_points = 0;  ///< most points in any frame
    double seconds = 0.0;   ///< wall time of solving and writing
};

/// Simulates config.solver.frames frames and writes DIR/cloth.0001.ply … (positions,
/// velocities, normals, faces), and when a collider moves DIR/colliders.0001.ply … (the moving
/// colliders as one mesh per frame, written before the frame it belongs to). Throws mstamp::Error
/// when DIR cannot be written (before any solving) or the solver goes unstable (frames before the
/// failing one stay on disk, the failing one is never written).
RunSummary run_cloth(const ClothConfig& config, const RunOptions& options);

/// The same for a fluid: DIR/water.0001.ply … (positions, velocities, ids, age).
RunSummary run_fluid(const FluidConfig& config, const RunOptions& options);

/// Throws mstamp::Error naming `dir` unless it exists (or can be created) and files can be
/// written into it.
void ensure_writable_directory(const std::string& dir);

}  // namespace mstamp::sim
