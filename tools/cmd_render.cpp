// mstamp render / mstamp prepare: a scene's stamps (clustered and shaded, or read back), then
// its frames rendered to an EXR sequence.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/io/tracks_io.h"
#include "render/contact_sheet.h"
#include "render/display.h"
#include "scenes/frame_stats.h"
#include "scenes/pipeline.h"
#include "scenes/render_limits.h"
#include "scenes/scene_desc.h"
#include "scenes/shot.h"
#include "stamps/stamps_io.h"
#include "tools/commands.h"
#include "tools/scene_input.h"

namespace mstamp::tools {

const char* const kRenderHelp =
    "usage: mstamp render SCENE [--frames A-B] [--spp N] [--noise-target E] [--resolution WxH] [--out DIR]\n"
    "                    [--resume] [--from CACHE | --stamps stamps.json | --tracks tracks.json]\n"
    "                    [--set POINTER=VALUE]...\n"
    "                    [--ocio CONFIG|$OCIO] [--display NAME] [--view NAME]\n\n"
    "Clusters and shades every layer over the scene's whole frame range (so any frame renders\n"
    "the same alone as in the whole shot), then renders the frames of --frames (default: all)\n"
    "with the scene's render section, writing one EXR per frame to its output pattern (or into\n"
    "DIR with --out). Each frame is written to a temporary and renamed: an interrupted run\n"
    "leaves no partial frame. --resume skips frames whose file is already a complete EXR.\n"
    "--from CACHE reads what `mstamp prepare` wrote; --stamps reads a stamps file, --tracks the\n"
    "tracks files of `mstamp cluster` (tracks.LAYER.json for several layers). A summary gives\n"
    "per-frame assembly, surfacing and render times and how many brush poses were built,\n"
    "reused and evicted. --set replaces a value of the scene file by JSON pointer before it is\n"
    "checked (--set /render/samples=4 --set /input/simulate/scale=0.25); it may be repeated.\n"
    "--noise-target E (render.noise_target) samples adaptively: each pixel stops once its\n"
    "estimated relative error is at most E (0.02 is 2%), from render.min_samples up to the\n"
    "samples of --spp or the scene; the spp AOV shows where samples went.\n"
    "The EXRs are scene-linear (Rec.709 primaries, D65, in their chromaticities). The contact sheet\n"
    "goes through the scene's render.color view, or --ocio CONFIG (a file, or $OCIO) with --display\n"
    "and --view (default: the config's); without a config, the built-in view (sRGB with a\n"
    "highlight shoulder above 0.6 linear).\n";

const char* const kPrepareHelp =
    "usage: mstamp prepare SCENE --out CACHE [--set POINTER=VALUE]...\n\n"
    "Runs input, selection, clustering and the motion shaders of a scene once and writes into\n"
    "CACHE what rendering needs: the tracks of every layer, stamps.json, a copy of the scene\n"
    "and prepared.json (mstamp.prepared/1). `mstamp render SCENE --from CACHE --frames A-B`\n"
    "then renders any chunk of frames without clustering again (what a farm does); give it the\n"
    "same --set overrides.\n";

namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The content hash prepared.json records, to notice a scene edited after `prepare`.
std::string scene_digest(const std::string& text, const std::vector<std::string>& overrides) {
    // FNV-1a 64 over the file and its overrides: a change detector, not a security measure.
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    for (const std::string& o : overrides)
        for (unsigned char c : "\n" + o) h = (h ^ c) * 1099511628211ull;
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

const char* const kPreparedFormat = "mstamp.prepared/1";

/// The stamps `mstamp prepare` left in `cache` for `scene` (their file in `*path`); throws when
/// they belong to another scene or the scene changed since.
stamps::StampSet read_prepared(const std::string& cache, const scenes::SceneDesc& scene,
                               std::string* path) {
    const std::string record_path = (fs::path(cache) / "prepared.json").string();
    std::error_code ec;
    if (!fs::exists(record_path, ec))
        throw Error(cache, "not a prepared cache (no prepared.json; run `mstamp prepare SCENE --out " + cache + "`)");
    nlohmann::json record;
    try {
        record = nlohmann::json::parse(core::read_file(record_path));
    } catch (const nlohmann::json::exception& e) {
        throw Error(record_path, std::string("not valid JSON: ") + e.what());
    }
    if (!record.is_object() || record.value("format", "") != kPreparedFormat)
        throw Error(record_path, std::string("format must be \"") + kPreparedFormat + "\"");
    const std::string digest = scene_digest(core::read_file(scene.path), scene.overrides);
    if (record.value("scene_digest", "") != digest)
        throw Error(record_path, "was prepared from another version of " + scene.path +
                                     "; run `mstamp prepare` again");
    *path = (fs::path(cache) / record.value("stamps", "stamps.json")).string();
    return stamps::read_stamps(*path);
}

/// Layer → brush → parameter and morph target names of `scene`: what a stamps file's params
/// and morph weights must name.
stamps::KnownShapes known_shapes(const scenes::SceneDesc& scene,
                                 const std::vector<std::unique_ptr<scenes::LayerBrushes>>& brushes) {
    stamps::KnownShapes known;
    for (size_t l = 0; l < scene.layers.size(); ++l) {
        auto& layer = known[scene.layers[l].name];
        for (size_t b = 0; b < scene.layers[l].brushes.size(); ++b) {
            stamps::BrushShapeNames& names = layer[scene.layers[l].brushes[b].name];
            const stamps::Brush& brush = *brushes[l]->brushes[b];
            for (const stamps::ParamInfo& p : brush.params()) names.params.push_back(p.name);
            names.morph_targets = brush.morph_targets();
        }
    }
    return known;
}

void print_frame_line(const scenes::FrameReport& r, int index, int count) {
    const size_t poses = r.prototypes.built + r.prototypes.reused;
    std::fprintf(stderr,
                 "frame %d (%d/%d): %zu stamps, %zu poses (%zu built, %zu reused, %zu evicted); assembly %.3fs, "
                 "base %.3fs, render %.2fs -> %s\n",
                 r.frame, index, count, r.stamps, poses, r.prototypes.built, r.prototypes.reused,
                 r.prototypes.evicted, r.assembly_seconds, r.surfacing_seconds, r.render_seconds, r.path.c_str());
}

void print_summary(const std::vector<scenes::FrameReport>& reports, int skipped, double seconds) {
    double assembly = 0, surfacing = 0, render = 0;
    size_t built = 0, reused = 0, evicted = 0, stamps = 0;
    for (const scenes::FrameReport& r : reports) {
        assembly += r.assembly_seconds;
        surfacing += r.surfacing_seconds;
        render += r.render_seconds;
        built += r.prototypes.built;
        reused += r.prototypes.reused;
        evicted += r.prototypes.evicted;
        stamps += r.stamps;
    }
    const double n = reports.empty() ? 1.0 : double(reports.size());
    std::printf("rendered %zu frame(s), skipped %d complete; %zu stamp instances; poses built %zu, reused %zu "
                "(%.1f%%), evicted %zu\n",
                reports.size(), skipped, stamps, built, reused,
                built + reused ? 100.0 * double(reused) / double(built + reused) : 0.0, evicted);
    std::printf("per frame: assembly %.3fs, base %.3fs, render %.2fs; total %.1fs\n", assembly / n, surfacing / n,
                render / n, seconds);
    if (!reports.empty())
        std::printf("frames: %s ... %s\n", reports.front().path.c_str(), reports.back().path.c_str());
}

/// Once every frame of the scene's range is on disk, a contact sheet of them beside the
/// frames (`shot.contact.png`). A sheet that cannot be made is a warning: the frames are fine.
void write_sheet_when_complete(const scenes::SceneDesc& scene, const std::string& out_dir,
                               const render::DisplayTransform& view) {
    std::vector<std::string> paths;
    std::vector<int> frames;
    for (int f = scene.frames.start; f <= scene.frames.end; ++f) {
        paths.push_back(scenes::frame_output_path(*scene.render, out_dir, f));
        frames.push_back(f);
        std::error_code ec;
        if (!fs::is_regular_file(paths.back(), ec)) return;
    }
    const std::string& pattern = scene.render->output;
    const std::string sheet = render::contact_sheet_path(
        out_dir.empty() ? pattern : (fs::path(out_dir) / fs::path(pattern).filename()).string());
    try {
        render::ContactSheetOptions options;
        options.display = &view;
        render::write_contact_sheet(paths, frames, sheet, options);
        std::printf("contact sheet: %s\n", sheet.c_str());
    } catch (const Error& e) {
        std::fprintf(stderr, "warning: no contact sheet: %s\n", e.what());
    }
}

}  // namespace

int run_render(Args& args) {
    const std::string scene_path = args.positional(0, "SCENE");
    const auto range_arg = args.frame_range("frames");
    scenes::ShotOptions options;
    if (args.get("spp")) options.samples = args.integer_in("spp", 1, 1, scenes::kMaxSamples);
    if (const std::optional<double> target = args.number("noise-target")) {
        if (!std::isfinite(*target) || *target < 0) args.fail("--noise-target must be a number >= 0 (0 is off)");
        options.noise_target = float(*target);
    }
    options.resolution = args.resolution("resolution");
    options.out_dir = args.get("out").value_or("");
    const bool resume = args.flag("resume");
    const std::optional<std::string> from = args.get("from");
    const std::optional<std::string> stamps_path = args.get("stamps");
    const std::optional<std::string> tracks_path = args.get("tracks");
    const std::vector<std::string> overrides = args.all("set");
    const std::optional<std::string> ocio = args.get("ocio"), display = args.get("display"), view = args.get("view");
    args.finish(1);
    if (int(from.has_value()) + int(stamps_path.has_value()) + int(tracks_path.has_value()) > 1)
        args.fail("give at most one of --from, --stamps and --tracks");
    const auto start = std::chrono::steady_clock::now();

    const scenes::SceneDesc scene = load_scene_with_warnings(scene_path, overrides);
    if (!scene.render) throw Error(scene_path, "the scene has no 'render' section; see scenes/README.md");
    if (range_arg &&
        (range_arg->first < scene.frames.start || range_arg->second > scene.frames.end))
        args.fail("--frames " + std::to_string(range_arg->first) + "-" +
                  std::to_string(range_arg->second) + " is outside the scene's frames " +
                  std::to_string(scene.frames.start) + "-" + std::to_string(scene.frames.end));
    const scenes::FrameRange range = scenes::frame_range(scene, range_arg);
    options.show_progress = core::Progress::is_terminal();
    render::DisplayDesc display_desc = scene.render->display;
    if (ocio || display || view) {
        display_desc.where = "mstamp render --ocio/--display/--view";
        if (ocio) display_desc.config = *ocio;
        if (display) display_desc.display = *display;
        if (view) display_desc.view = *view;
    }
    const std::unique_ptr<render::DisplayTransform> sheet_view = render::make_display(display_desc);

    // Which frames need rendering; a complete shot needs no clustering at all.
    std::vector<int> pending;
    int skipped = 0;
    for (int f = range.first; f <= range.second; ++f) {
        if (resume && scenes::is_complete_frame(scenes::frame_output_path(*scene.render, options.out_dir, f))) {
            ++skipped;
            continue;
        }
        pending.push_back(f);
    }

    std::vector<std::unique_ptr<scenes::LayerBrushes>> brushes;
    for (const scenes::LayerDesc& layer : scene.layers) brushes.push_back(scenes::load_brushes(layer));
    stamps::StampSet set;
    if (!pending.empty()) {
        if (from || stamps_path) {
            // Stamps from a file: every name they use must be the scene's, checked before any
            // frame.
            std::string path = stamps_path.value_or("");
            set = from ? read_prepared(*from, scene, &path) : stamps::read_stamps(path);
            stamps::check_stamp_names(set, known_brushes(scene, brushes), path);
            stamps::check_stamp_shapes(set, known_shapes(scene, brushes), path);
        } else {
            std::vector<std::string> warnings;
            set = scenes::shade_layers(scene, layer_tracks(scene, tracks_path), brushes, &warnings);
            for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        }
    }

    std::vector<scenes::FrameReport> reports;
    if (!pending.empty()) {
        if (scene.render->base.mode != render::BaseMode::Hidden) ensure_scene_input(scene, range);
        core::Sequence input = scenes::open_input(scene, range);
        scenes::ShotRenderer renderer(scene, brushes, set, options);
        for (size_t i = 0; i < pending.size(); ++i) {
            reports.push_back(renderer.write_frame(pending[i], input));
            // The frame's figures beside it, for mstamp report --html (the EXRs stay as they
            // are); the frame is done either way, so a sidecar that cannot be written is a warning.
            try {
                scenes::write_frame_stats(reports.back());
            } catch (const Error& e) {
                std::fprintf(stderr, "warning: %s\n", e.what());
            }
            print_frame_line(reports.back(), int(i) + 1, int(pending.size()));
        }
    }
    print_summary(reports, skipped, seconds_since(start));
    write_sheet_when_complete(scene, options.out_dir, *sheet_view);
    return 0;
}

int run_prepare(Args& args) {
    const std::string scene_path = args.positional(0, "SCENE");
    const std::string cache = args.require("out");
    const std::vector<std::string> overrides = args.all("set");
    args.finish(1);
    const auto start = std::chrono::steady_clock::now();
    const scenes::SceneDesc scene = load_scene_with_warnings(scene_path, overrides);
    const std::string scene_text = core::read_file(scene_path);

    std::vector<std::unique_ptr<scenes::LayerBrushes>> brushes;
    for (const scenes::LayerDesc& layer : scene.layers) brushes.push_back(scenes::load_brushes(layer));
    const std::vector<core::Tracks> tracks = layer_tracks(scene, std::nullopt);
    std::vector<std::string> warnings;
    const stamps::StampSet set = scenes::shade_layers(scene, tracks, brushes, &warnings);
    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());

    // The record goes last: a cache without it is not used.
    core::make_directories(cache);
    nlohmann::json record = {{"format", kPreparedFormat},
                             {"scene", fs::absolute(scene_path).lexically_normal().string()},
                             {"scene_digest", scene_digest(scene_text, scene.overrides)},
                             {"frames", {scene.frames.start, scene.frames.end}},
                             {"stamps", "stamps.json"},
                             {"tracks", nlohmann::json::array()}};
    const std::string tracks_out = (fs::path(cache) / "tracks.json").string();
    for (size_t i = 0; i < tracks.size(); ++i) {
        const std::string path = scenes::layer_tracks_path(tracks_out, scene, i);
        core::write_tracks(path, tracks[i]);
        record["tracks"].push_back(fs::path(path).filename().string());
    }
    stamps::write_stamps((fs::path(cache) / "stamps.json").string(), set);
    core::write_file_atomically((fs::path(cache) / "scene.json").string(),
                                [&](std::ostream& o) { o << scene_text; });
    core::write_file_atomically((fs::path(cache) / "prepared.json").string(),
                                [&](std::ostream& o) { o << record.dump(2) << "\n"; });
    std::printf("%s: %zu stamp instances over %zu frames from %zu layer(s), %.2fs\n", cache.c_str(),
                set.instance_count(), set.frames.size(), scene.layers.size(), seconds_since(start));
    return 0;
}

}  // namespace mstamp::tools
