// Loading a command's scene; simulate-on-demand for scene inputs.
#include "tools/scene_input.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/io/frame_pattern.h"
#include "core/progress.h"
#include "tools/sim/sim_config.h"
#include "tools/sim/simulation.h"

namespace mstamp::tools {

scenes::SceneDesc load_scene_with_warnings(const std::string& path,
                                           const std::vector<std::string>& overrides) {
    scenes::SceneDesc scene = scenes::load_scene(path, overrides);
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    return scene;
}

void ensure_scene_input(const scenes::SceneDesc& scene, const scenes::FrameRange& range) {
    if (!scene.input.simulate) return;
    const scenes::SimulateDesc& s = *scene.input.simulate;
    const core::FramePattern pattern(scene.input.path);
    bool complete = true;
    for (int f = range.first; f <= range.second && complete; ++f) {
        std::error_code ec;
        complete = std::filesystem::exists(pattern.path(f), ec);
    }
    if (complete) return;

    sim::RunOptions options;
    options.out_dir = s.cache;
    auto run = [&](auto config, auto runner) {
        sim::apply_scale(config, s.scale);
        core::Progress progress("simulate " + config.solver.name, config.solver.frames);
        options.on_frame = [&](int) { progress.advance(); };
        const sim::RunSummary summary = runner(config, options);
        progress.finish();
        std::fprintf(stderr, "%s: simulated %d frames, %zu points (max %zu), %.2f s -> %s\n",
                     config.solver.name.c_str(), summary.frames, summary.points, summary.max_points,
                     summary.seconds, summary.pattern.c_str());
    };
    try {
        if (s.kind == "cloth") run(sim::load_cloth_config(s.config), sim::run_cloth);
        else run(sim::load_fluid_config(s.config), sim::run_fluid);
    } catch (const Error& e) {
        rethrow_with_context(e, scene.input.where + "/simulate");
    }
}

}  // namespace mstamp::tools
