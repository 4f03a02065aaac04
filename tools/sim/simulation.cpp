// Runs the cloth and fluid solvers frame by frame and writes their PLY sequences.
#include "tools/sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/io/ply_io.h"
#include "tools/sim/cloth_solver.h"
#include "tools/sim/collider_mesh.h"
#include "tools/sim/fluid_solver.h"

namespace mstamp::sim {
namespace {

std::string frame_path(const std::string& dir, const std::string& stem, int frame) {
    char name[64];
    std::snprintf(name, sizeof name, "%s.%04d.ply", stem.c_str(), frame);
    return (std::filesystem::path(dir) / name).string();
}

template <typename Solver, typename Config>
RunSummary run(const Config& config, const RunOptions& options, const std::string& stem) {
    ensure_writable_directory(options.out_dir);
    const auto start = std::chrono::steady_clock::now();
    Solver solver(config);
    RunSummary summary;
    summary.pattern = (std::filesystem::path(options.out_dir) / (stem + ".####.ply")).string();
    const bool has_moving = has_moving_colliders(config.solver.colliders);
    for (int f = 1; f <= config.solver.frames; ++f) {
        solver.advance_frame();
        const core::Frame frame = solver.output_frame();
        if (has_moving)
            core::write_ply(
                frame_path(options.out_dir, "colliders", f),
                moving_collider_mesh(config.solver.colliders, solver.time_seconds(), f));
        core::write_ply(frame_path(options.out_dir, stem, f), frame);
        summary.frames = f;
        summary.points = frame.size();
        summary.max_points = std::max(summary.max_points, frame.size());
        if (options.on_frame) options.on_frame(f);
    }
    summary.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
}

}  // namespace

void ensure_writable_directory(const std::string& dir) {
    if (dir.empty()) throw Error("--out", "the output folder is empty");
    core::make_directories(dir);
    const std::string probe = (std::filesystem::path(dir) / ".mstamp_write_test").string();
    try {
        core::write_file_atomically(probe, [](std::ostream& out) { out << "ok\n"; });
    } catch (const Error&) {
        throw Error(dir, "the output folder cannot be written");
    }
    std::error_code ec;
    std::filesystem::remove(probe, ec);
}

RunSummary run_cloth(const ClothConfig& config, const RunOptions& options) {
    return run<ClothSolver>(config, options, "cloth");
}

RunSummary run_fluid(const FluidConfig& config, const RunOptions& options) {
    return run<FluidSolver>(config, options, "water");
}

}  // namespace mstamp::sim
