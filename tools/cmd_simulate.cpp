// mstamp simulate: runs a demo cloth or fluid scenario and writes its PLY sequence.
#include <cstdio>
#include <optional>

#include "core/error.h"
#include "core/progress.h"
#include "scenes/render_limits.h"
#include "tools/commands.h"
#include "tools/sim/sim_config.h"
#include "tools/sim/simulation.h"

namespace mstamp::tools {

const char* const kSimulateHelp =
    "usage: mstamp simulate cloth|fluid CONFIG --out DIR [--scale S] [--frames N] [--threads N]\n\n"
    "Runs a demo simulation described by a JSON config (scenes/sims/*.json) and writes one\n"
    "PLY per frame: DIR/cloth.0001.ply ... (positions, velocities, normals, faces) or\n"
    "DIR/water.0001.ply ... (positions, velocities, ids, age in frames since emission);\n"
    "when a collider moves (keys, or attached to a glTF node), also DIR/colliders.0001.ply ...\n"
    "(the moving colliders as one mesh per frame). Keys: scenes/sims/README.md.\n\n"
    "  --out DIR     output folder (created when missing)\n"
    "  --scale S     resolution factor: the cloth grid's cells per side are multiplied by S,\n"
    "                the fluid's particle spacing is divided by S (default 1)\n"
    "  --frames N    simulate N frames instead of the config's count\n\n"
    "Runs are deterministic: the same config gives the same files for any thread count.\n"
    "A solver that goes unstable stops with a message naming the frame; that frame is not\n"
    "written.\n";

int run_simulate(Args& args) {
    const std::string kind = args.positional(0, "the scenario kind (cloth or fluid)");
    if (kind != "cloth" && kind != "fluid")
        args.fail("unknown scenario kind '" + kind + "' (expected cloth or fluid)");
    const std::string path = args.positional(1, "CONFIG");
    const std::string out = args.require("out");
    const double scale = args.number("scale", 1.0);
    if (!(scale > 0.0)) args.fail("--scale must be > 0");
    const std::optional<std::string> frames_text = args.get("frames");
    std::optional<int> frames;
    if (frames_text) {
        frames = args.integer_in("frames", 0, 1, scenes::kMaxFrameCount);
    }
    args.finish(2);

    const std::string type = sim::scenario_type(path);
    if (type != kind)
        throw Error(path + ":/type",
                    "is '" + type + "', but 'mstamp simulate " + kind + "' was asked for");

    sim::RunSummary summary;
    std::string name;
    int total = 0;
    auto run_with_progress = [&](auto& config, auto runner) {
        sim::apply_scale(config, scale);
        if (frames) config.solver.frames = *frames;
        name = config.solver.name;
        total = config.solver.frames;
        core::Progress progress("simulate " + name, total);
        sim::RunOptions options;
        options.out_dir = out;
        options.on_frame = [&](int) { progress.advance(); };
        summary = runner(config, options);
        progress.finish();
    };
    if (kind == "cloth") {
        sim::ClothConfig config = sim::load_cloth_config(path);
        run_with_progress(config, sim::run_cloth);
    } else {
        sim::FluidConfig config = sim::load_fluid_config(path);
        run_with_progress(config, sim::run_fluid);
    }
    std::printf("%s: %d frames, %zu points (max %zu), %.2f s -> %s\n", name.c_str(), summary.frames,
                summary.points, summary.max_points, summary.seconds, summary.pattern.c_str());
    return 0;
}

}  // namespace mstamp::tools
