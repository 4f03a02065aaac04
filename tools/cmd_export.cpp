// mstamp export: a scene's stamps for other DCCs, as one animated glTF scene or as per-frame
// baked geometry (PLY with per-vertex stamp, brush and cluster ids, or OBJ).
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/io/frame_pattern.h"
#include "core/io/gltf_scene_writer.h"
#include "core/io/obj_io.h"
#include "core/io/ply_io.h"
#include "scenes/pipeline.h"
#include "scenes/scene_desc.h"
#include "scenes/shot.h"
#include "scenes/stamp_export.h"
#include "stamps/stamps_io.h"
#include "tools/commands.h"
#include "tools/scene_input.h"

namespace mstamp::tools {

const char* const kExportHelp =
    "usage: mstamp export SCENE --out FILE [--frames A-B] [--layer NAME]\n"
    "                    [--stamps stamps.json | --tracks tracks.json] [--set POINTER=VALUE]...\n\n"
    "Writes a scene's stamps (clustered and shaded over the whole shot as `mstamp render` does, "
    "or\n"
    "read from --stamps / --tracks) for other tools, over --frames (default: all) and one layer\n"
    "(default: all). FILE decides the format:\n"
    "  shot.glb, shot.gltf   one animated glTF 2.0 scene: a node `layer/stamp_id` per stamp keyed\n"
    "                        on every frame (scale 0 on STEP keys where the stamp is absent), the\n"
    "                        brush's meshes, skins and morph targets instanced under it with its\n"
    "                        clip baked per frame; procedural brushes baked, one mesh per pose;\n"
    "                        layer, stamp, cluster and brush ids in the node's extras. Time 0 is\n"
    "                        the first exported frame. Opacity and tint, which glTF cannot carry,\n"
    "                        are listed in one warning and kept in the extras.\n"
    "  shot.####.ply         per frame, every drawn stamp posed and placed as the renderer draws\n"
    "                        it, with per-vertex int properties stamp_id, brush, cluster.\n"
    "  shot.####.obj         the same geometry as OBJ (no ids).\n"
    "Every file is written to a temporary and renamed; when a frame of a sequence cannot be\n"
    "written, the frames this run wrote are removed again.\n";

namespace {

namespace fs = std::filesystem;

enum class ExportFormat { Glb, Gltf, Ply, Obj };

std::string lower_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

ExportFormat format_of(Args& args, const std::string& out) {
    const std::string ext = lower_extension(out);
    const bool is_sequence = core::FramePattern(out).is_sequence();
    if (ext == ".glb" || ext == ".gltf") {
        if (is_sequence)
            args.fail("--out " + out + ": a glTF export is one file; drop the frame field");
        return ext == ".glb" ? ExportFormat::Glb : ExportFormat::Gltf;
    }
    if (ext == ".ply" || ext == ".obj") {
        if (!is_sequence)
            args.fail("--out " + out + ": a " + ext +
                      " export is one file per frame; name it with a frame field (" +
                      fs::path(out).stem().string() + ".####" + ext + ")");
        return ext == ".ply" ? ExportFormat::Ply : ExportFormat::Obj;
    }
    args.fail("--out " + out + ": unknown format '" + ext +
              "'; expected .glb, .gltf, NAME.####.ply or NAME.####.obj");
}

/// Fails early, before any clustering, when the output folder cannot be made or written.
void check_writable(const std::string& out) {
    const fs::path parent = fs::path(out).parent_path();
    const std::string dir = parent.empty() ? "." : parent.string();
    core::make_directories(dir);
    const std::string probe = (fs::path(dir) / ".mstamp-export-probe").string();
    core::write_file_atomically(probe, [](std::ostream& o) { o << "probe\n"; });
    std::error_code ec;
    fs::remove(probe, ec);
}

core::Mesh mesh_of(const core::Frame& f) {
    core::Mesh m;
    m.positions = f.positions;
    m.normals = f.normals;
    m.triangles = f.triangles;
    return m;
}

/// Writes every frame of a baked sequence; on failure removes what it wrote and rethrows.
void write_sequence(const std::string& out, ExportFormat format, const scenes::FrameRange& range,
                    const std::function<scenes::BakedFrame(int)>& bake) {
    const core::FramePattern pattern(out);
    std::vector<std::string> written;
    size_t vertices = 0;
    try {
        for (int f = range.first; f <= range.second; ++f) {
            scenes::BakedFrame baked = bake(f);
            const std::string path = pattern.path(f);
            vertices += baked.geometry.positions.size();
            if (format == ExportFormat::Ply) {
                core::PlyWriteOptions options;
                options.int_channels = {{"stamp_id", std::move(baked.stamp_ids)},
                                        {"brush", std::move(baked.brushes)},
                                        {"cluster", std::move(baked.clusters)}};
                core::write_ply(path, baked.geometry, options);
            } else {
                const std::string text = core::encode_obj(
                    mesh_of(baked.geometry), "mstamp export: stamps of frame " + std::to_string(f));
                core::write_file_atomically(path, [&](std::ostream& o) { o << text; });
            }
            written.push_back(path);
        }
    } catch (...) {
        std::error_code ec;
        for (const std::string& p : written) fs::remove(p, ec);
        throw;
    }
    std::printf("%s: %zu frame(s), %zu vertices; %s ... %s\n", out.c_str(), written.size(),
                vertices, written.front().c_str(), written.back().c_str());
}

}  // namespace

int run_export(Args& args) {
    const std::string scene_path = args.positional(0, "SCENE");
    const std::string out = args.require("out");
    const auto range_arg = args.frame_range("frames");
    const std::string layer = args.get("layer").value_or("");
    const std::optional<std::string> stamps_path = args.get("stamps");
    const std::optional<std::string> tracks_path = args.get("tracks");
    const std::vector<std::string> overrides = args.all("set");
    args.finish(1);
    if (stamps_path && tracks_path) args.fail("give at most one of --stamps and --tracks");
    const ExportFormat format = format_of(args, out);

    const scenes::SceneDesc scene = load_scene_with_warnings(scene_path, overrides);
    if (range_arg &&
        (range_arg->first < scene.frames.start || range_arg->second > scene.frames.end))
        args.fail("--frames " + std::to_string(range_arg->first) + "-" +
                  std::to_string(range_arg->second) + " is outside the scene's frames " +
                  std::to_string(scene.frames.start) + "-" + std::to_string(scene.frames.end));
    if (!layer.empty()) {
        std::string names;
        bool found = false;
        for (const scenes::LayerDesc& l : scene.layers) {
            found = found || l.name == layer;
            names += (names.empty() ? "" : ", ") + l.name;
        }
        if (!found)
            args.fail("--layer " + layer + ": " + scene_path +
                      " has no such layer (layers: " + names + ")");
    }
    try {
        check_writable(out);
    } catch (const Error& e) {
        args.fail("--out " + out + ": the folder cannot be written (" + e.message() + ")");
    }
    const scenes::FrameRange range = scenes::frame_range(scene, range_arg);

    std::vector<std::unique_ptr<scenes::LayerBrushes>> loaded;
    for (const scenes::LayerDesc& l : scene.layers) loaded.push_back(scenes::load_brushes(l));
    stamps::StampSet set;
    if (stamps_path) {
        set = stamps::read_stamps(*stamps_path);
        stamps::check_stamp_names(set, known_brushes(scene, loaded), *stamps_path);
    } else {
        std::vector<std::string> warnings;
        set = scenes::shade_layers(scene, layer_tracks(scene, tracks_path), loaded, &warnings);
        for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    }
    const scenes::ShotBrushes brushes = scenes::collect_brushes(scene, loaded);

    if (format == ExportFormat::Glb || format == ExportFormat::Gltf) {
        const scenes::GltfExport e = scenes::export_gltf(set, brushes, {range, layer}, scene.path);
        if (!e.warning.empty())
            std::fprintf(stderr, "warning: %s: %s\n", out.c_str(), e.warning.c_str());
        const std::string bytes = core::encode_gltf(e.asset, e.extras, format == ExportFormat::Glb);
        core::write_file_atomically(
            out, [&](std::ostream& o) { o.write(bytes.data(), std::streamsize(bytes.size())); });
        std::printf(
            "%s: %zu stamp node(s) over frames %d-%d (%zu nodes, %zu meshes of which %zu baked "
            "poses, %zu skins; %zu glTF-brush stamp(s) deformed, blended or re-weighted, baked "
            "pose by pose), %zu bytes\n",
            out.c_str(), e.stamp_nodes, range.first, range.second, e.asset.nodes.size(),
            e.asset.meshes.size(), e.procedural_meshes, e.asset.skins.size(), e.reshaped_stamps,
            bytes.size());
        return 0;
    }
    write_sequence(out, format, range,
                   [&](int f) { return scenes::bake_frame(set, f, brushes, layer, scene.path); });
    return 0;
}

}  // namespace mstamp::tools
