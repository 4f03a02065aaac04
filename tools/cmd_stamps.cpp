// mstamp stamps: runs the motion shaders over cluster tracks and writes the stamps per frame.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/io/tracks_io.h"
#include "scenes/pipeline.h"
#include "scenes/scene_desc.h"
#include "stamps/brush.h"
#include "stamps/brush_catalog.h"
#include "stamps/lua_shader.h"
#include "stamps/stamp_engine.h"
#include "stamps/stamps_io.h"
#include "tools/commands.h"
#include "tools/scene_input.h"

namespace mstamp::tools {

const char* const kStampsHelp =
    "usage: mstamp stamps SCENE [--tracks tracks.json] [--frames A-B] [--set POINTER=VALUE]...\n"
    "                     --out stamps.json\n"
    "       mstamp stamps --tracks tracks.json --shader S.lua [--brushes DIR] [--layer NAME]\n"
    "                     --out stamps.json\n\n"
    "Runs each layer's motion shader once per cluster per frame and writes the stamps it\n"
    "places (mstamp.stamps/1). From a scene, the layers are clustered first, unless --tracks\n"
    "names the files `mstamp cluster SCENE` wrote (tracks.LAYER.json for several layers).\n"
    "Standalone, --brushes DIR makes every .glb/.gltf in DIR a brush named by its file stem;\n"
    "the procedural brushes spring, petal and leaf are always there. A shader error stops the\n"
    "run with file.lua:LINE: message (layer L, cluster C, frame F) and writes nothing.\n";

namespace {

void print_summary(const std::string& out, const stamps::StampSet& set, size_t layers, double seconds) {
    std::printf("%s: %zu stamp instances over %zu frames from %zu layer(s), %.2fs\n", out.c_str(),
                set.instance_count(), set.frames.size(), layers, seconds);
}

int stamps_scene(Args& args, const std::string& scene_path) {
    const auto range = args.frame_range("frames");
    const std::optional<std::string> tracks_path = args.get("tracks");
    const std::string out = args.require("out");
    const std::vector<std::string> overrides = args.all("set");
    args.finish(1);
    const auto start = std::chrono::steady_clock::now();
    const scenes::SceneDesc scene = load_scene_with_warnings(scene_path, overrides);
    std::vector<std::unique_ptr<scenes::LayerBrushes>> brushes;
    for (const scenes::LayerDesc& layer : scene.layers) brushes.push_back(scenes::load_brushes(layer));
    std::vector<core::Tracks> tracks;
    for (size_t i = 0; i < scene.layers.size(); ++i) {
        if (tracks_path) {
            tracks.push_back(core::read_tracks(scenes::layer_tracks_path(*tracks_path, scene, i)));
            continue;
        }
        ensure_scene_input(scene, scenes::frame_range(scene, range));
        core::Sequence input = scenes::open_input(scene, scenes::frame_range(scene, range));
        tracks.push_back(scenes::cluster_layer(scene.layers[i], input));
    }
    std::vector<std::string> warnings;
    const stamps::StampSet set = scenes::shade_layers(scene, tracks, brushes, &warnings);
    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    stamps::write_stamps(out, set);
    print_summary(out, set, scene.layers.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return 0;
}

int stamps_standalone(Args& args) {
    const std::string tracks_path = args.require("tracks");
    const std::string shader_path = args.require("shader");
    const std::optional<std::string> brush_dir = args.get("brushes");
    const std::string layer_name = args.get("layer").value_or(std::filesystem::path(shader_path).stem().string());
    const std::string out = args.require("out");
    args.finish(0);
    const auto start = std::chrono::steady_clock::now();

    std::vector<std::unique_ptr<stamps::Brush>> brushes;
    stamps::InMemoryBrushCatalog catalog;
    auto add = [&](const std::string& name, const std::string& spec) {
        std::unique_ptr<stamps::Brush> b = stamps::open_brush(spec);
        catalog.add(stamps::brush_info(*b, name));
        brushes.push_back(std::move(b));
    };
    for (const char* procedural : {"spring", "petal", "leaf"}) add(procedural, procedural);
    if (brush_dir) {
        std::error_code ec;
        if (!std::filesystem::is_directory(*brush_dir, ec)) throw Error(*brush_dir, "no such folder");
        std::vector<std::filesystem::path> files;
        for (const auto& entry : std::filesystem::directory_iterator(*brush_dir))
            if (entry.path().extension() == ".glb" || entry.path().extension() == ".gltf") files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        for (const auto& f : files) add(f.stem().string(), f.string());
    }
    const core::Tracks tracks = core::read_tracks(tracks_path);
    stamps::ShaderLayer layer;
    layer.name = layer_name;
    layer.shader = {shader_path, core::read_file(shader_path)};
    layer.tracks = &tracks;
    layer.brushes = &catalog;
    const stamps::StampSet set = stamps::evaluate_stamps({layer});
    stamps::write_stamps(out, set);
    print_summary(out, set, 1, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return 0;
}

}  // namespace

int run_stamps(Args& args) {
    if (!args.positional().empty()) return stamps_scene(args, args.positional(0, "SCENE"));
    return stamps_standalone(args);
}

}  // namespace mstamp::tools
