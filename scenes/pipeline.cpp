// Scene stages wired from validated records, in pipeline order.
#include "scenes/pipeline.h"

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_pointer.h"
#include "core/selection.h"
#include "stamps/lua_score.h"
#include "stamps/lua_shader.h"
#include "stamps/stamp_engine.h"

namespace mstamp::scenes {

namespace fs = std::filesystem;

FrameRange frame_range(const SceneDesc& scene, const std::optional<FrameRange>& override) {
    if (override) return *override;
    return {scene.frames.start, scene.frames.end};
}

core::Sequence open_input(const SceneDesc& scene, const FrameRange& range) {
    core::SequenceOptions options;
    options.fps = scene.frames.fps;
    options.first = range.first;
    options.last = range.second;
    core::Sequence seq = core::Sequence::open(scene.input.path, options);
    const std::vector<int> missing = seq.missing_frames();
    if (!missing.empty())
        throw Error(scene.input.where, "the input " + scene.input.path + " lacks " + std::to_string(missing.size()) +
                                           " frame(s) of the range " + std::to_string(range.first) + "-" +
                                           std::to_string(range.second) + ", first " +
                                           std::to_string(missing.front()));
    return seq;
}

core::Tracks cluster_layer(const LayerDesc& layer, core::Sequence& input, const std::string& labels_dir,
                           core::ClusterSummary* summary) {
    core::ClusterJob job;
    job.params = layer.cluster;
    job.labels_dir = labels_dir;
    job.progress_label = "cluster " + layer.name;
    std::unique_ptr<stamps::LuaScore> score;
    const std::string file = layer.where.substr(0, layer.where.find(":/"));
    if (!layer.select.rule_json.empty()) {
        job.rule = core::parse_rule_json(layer.select.rule_json, file, layer.select.rule_pointer);
        if (!layer.select.exit_rule_json.empty())
            job.exit_rule = core::parse_rule_json(layer.select.exit_rule_json, file,
                                                  layer.select.exit_rule_pointer);
    } else if (!layer.select.score_path.empty()) {
        score = std::make_unique<stamps::LuaScore>(
            stamps::ShaderSource{layer.select.score_path, core::read_file(layer.select.score_path)});
        job.score_threshold = layer.select.score_threshold;
        job.score_exit_threshold = layer.select.score_exit_threshold;
        // The script may read any feature: offer every standard one the frame supports.
        job.selector_features = {"P.x", "P.y", "P.z", "V.x", "V.y", "V.z", "speed", "N.x", "N.y", "N.z", "frame",
                                 "time", "age"};
        job.scorer = [&score](const core::FeatureTable& t, const core::Frame&) {
            return score->evaluate(t);
        };
    }
    job.hold = layer.select.hold;
    return core::cluster_sequence(input, job, summary);
}

std::unique_ptr<LayerBrushes> load_brushes(const LayerDesc& layer) {
    auto out = std::make_unique<LayerBrushes>();
    for (const BrushDesc& b : layer.brushes) {
        try {
            std::unique_ptr<stamps::Brush> brush = stamps::open_brush(b.path.empty() ? b.procedural : b.path);
            brush->set_pose_rate(b.pose_rate);
            stamps::BrushInfo info = stamps::brush_info(*brush, b.name);
            if (b.forward) info.forward = *b.forward;
            if (b.up) info.up = *b.up;
            out->catalog.add(std::move(info));
            out->brushes.push_back(std::move(brush));
        } catch (const Error& e) {
            rethrow_with_context(e, b.where + ": while loading brush \"" + b.name + "\"");
        }
    }
    return out;
}

stamps::StampSet shade_layers(const SceneDesc& scene, const std::vector<core::Tracks>& tracks,
                              const std::vector<std::unique_ptr<LayerBrushes>>& brushes,
                              std::vector<std::string>* warnings) {
    MSTAMP_CHECK(tracks.size() == scene.layers.size() && brushes.size() == scene.layers.size());
    std::vector<stamps::ShaderLayer> layers;
    for (size_t i = 0; i < scene.layers.size(); ++i) {
        const LayerDesc& l = scene.layers[i];
        stamps::ShaderLayer layer;
        layer.name = l.name;
        layer.shader = {l.shader.path, core::read_file(l.shader.path)};
        layer.tracks = &tracks[i];
        layer.brushes = &brushes[i]->catalog;
        layer.params = l.shader.params;
        layers.push_back(std::move(layer));
    }
    stamps::StampRunStats stats;
    stamps::StampSet set = stamps::evaluate_stamps(layers, &stats);
    if (warnings)
        for (size_t i = 0; i < scene.layers.size(); ++i)
            for (const std::string& name : stats.unread_params.at(i))
                warnings->push_back(scene.layers[i].shader.where + "/params/" + core::json_pointer_token(name) +
                                    ": the shader never reads params." + name);
    return set;
}

std::string layer_tracks_path(const std::string& out, const SceneDesc& scene, size_t index) {
    if (scene.layers.size() == 1) return out;
    fs::path p(out);
    const std::string stem = p.stem().string() + "." + scene.layers[index].name;
    return (p.parent_path() / (stem + p.extension().string())).string();
}

}  // namespace mstamp::scenes
