// Loading a command's scene; simulate-on-demand for scene inputs.
#include "tools/scene_input.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/io/frame_pattern.h"
#include "core/progress.h"
#include "core/io/tracks_io.h"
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

std::vector<core::Tracks> layer_tracks(const scenes::SceneDesc& scene, const std::optional<std::string>& tracks_path) {
    std::vector<core::Tracks> tracks;
    const scenes::FrameRange all = scenes::frame_range(scene, std::nullopt);
    for (size_t i = 0; i < scene.layers.size(); ++i) {
        if (tracks_path) {
            tracks.push_back(core::read_tracks(scenes::layer_tracks_path(*tracks_path, scene, i)));
            continue;
        }
        ensure_scene_input(scene, all);
        core::Sequence input = scenes::open_input(scene, all);
        core::ClusterSummary summary;
        tracks.push_back(scenes::cluster_layer(scene.layers[i], input, "", &summary));
        std::fprintf(stderr, "layer %s: %zu clusters over %d frames\n", scene.layers[i].name.c_str(),
                     tracks.back().clusters.size(), all.second - all.first + 1);
    }
    return tracks;
}

stamps::KnownBrushes known_brushes(
    const scenes::SceneDesc& scene,
    const std::vector<std::unique_ptr<scenes::LayerBrushes>>& brushes) {
    stamps::KnownBrushes known;
    for (size_t l = 0; l < scene.layers.size(); ++l) {
        auto& layer = known[scene.layers[l].name];
        for (size_t b = 0; b < scene.layers[l].brushes.size(); ++b) {
            auto& clips = layer[scene.layers[l].brushes[b].name];
            for (const stamps::ClipInfo& c : brushes[l]->brushes[b]->clips())
                clips.push_back(c.name);
        }
    }
    return known;
}

}  // namespace mstamp::tools
