// mstamp turntable: renders a lookdev turntable of one brush to an EXR sequence.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/film.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "render/turntable.h"
#include "scenes/render_limits.h"
#include "stamps/brush.h"
#include "tools/commands.h"

namespace mstamp::tools {

const char* const kTurntableHelp =
    "usage: mstamp turntable ASSET.glb [--frames N] [--clip NAME|none] [--resolution WxH]\n"
    "                        [--spp N] [--seed S] [--out DIR] [--threads N]\n\n"
    "The lookdev check of a brush: ASSET (a .gltf/.glb file, or spring, petal, leaf) on a grey\n"
    "ground disc under a studio rig (key, fill and rim softboxes that turn with the camera) and\n"
    "a sky, the camera circling it once over the frames. The camera is framed from the asset's\n"
    "bounding sphere over the frames played, so any asset size fills the frame.\n"
    "  --frames N         frames over the full circle (default 48)\n"
    "  --clip NAME|none   clip to play, advancing 1/24 s per frame and looping (default: the\n"
    "                     asset's first clip; none: the rest pose)\n"
    "  --resolution WxH   default 480x270\n"
    "  --spp N            samples per pixel (default 32)\n"
    "  --seed S           sampler seed (default 1)\n"
    "  --out DIR          default out/turntable\n"
    "Writes DIR/<asset stem>.0001.exr ... (beauty, albedo, N, Z and the stamp_id, cluster_id\n"
    "and brush AOVs; the asset is stamp 0), each frame to a temporary name then renamed.\n";

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int run_turntable(Args& args) {
    const std::string spec = args.positional(0, "ASSET.glb");
    render::TurntableOptions options;
    options.frames = args.integer_in("frames", options.frames, 1, scenes::kMaxFrameCount);
    const std::optional<std::string> clip_name = args.get("clip");
    const std::optional<std::pair<int, int>> resolution = args.resolution("resolution");
    options.samples = args.integer_in("spp", options.samples, 1, scenes::kMaxSamples);
    const int seed = args.integer("seed", int(options.seed));
    const std::string out_dir = args.get("out").value_or("out/turntable");
    args.finish(1);
    if (seed < 0) args.fail("--seed must be >= 0, got " + std::to_string(seed));
    options.seed = uint32_t(seed);
    if (resolution) std::tie(options.width, options.height) = *resolution;
    if (clip_name && clip_name->empty()) args.fail("--clip needs a clip name or 'none'");

    // Everything that can be wrong with the input is found before anything is written.
    const std::unique_ptr<stamps::Brush> brush = stamps::open_brush(spec);
    const std::vector<stamps::ClipInfo> clips = brush->clips();
    if (!clip_name) options.clip = clips.empty() ? -1 : 0;
    else if (*clip_name != "none") {
        try {
            options.clip = brush->clip_index(*clip_name);
        } catch (const Error& e) {
            rethrow_with_context(e, "mstamp turntable --clip");
        }
    }
    render::Turntable turntable(*brush, options, "mstamp turntable " + spec);

    const std::string stem = std::filesystem::path(spec).stem().string();
    const std::string clip_text = options.clip < 0 ? "rest pose" : "clip '" + clips[size_t(options.clip)].name + "'";
    std::printf("turntable %s (%s): %d frames %dx%d, %d spp; bounding radius %.4g, camera at %.4g\n", spec.c_str(),
                clip_text.c_str(), options.frames, options.width, options.height, options.samples,
                double(turntable.radius()), double(turntable.camera_distance()));
    std::fflush(stdout);
    core::make_directories(out_dir);

    const auto start = std::chrono::steady_clock::now();
    double assembly_total = 0, render_total = 0;
    render::Film film;
    for (int f = 0; f < options.frames; ++f) {
        const auto frame_start = std::chrono::steady_clock::now();
        render::ShotFrameStats shot_stats;
        const std::unique_ptr<render::Scene> scene = turntable.scene(f, &shot_stats);
        const double assembly = seconds_since(frame_start);
        render::RenderStats stats;
        render::render(*scene, film, &stats);
        char name[64];
        std::snprintf(name, sizeof name, ".%04d.exr", f + 1);
        const std::string path = (std::filesystem::path(out_dir) / (stem + name)).string();
        render::write_exr(path, render::film_to_image(film, stats, options.samples, options.seed, f + 1));
        const double total = seconds_since(frame_start);
        assembly_total += assembly;
        render_total += stats.seconds;
        std::printf("frame %d/%d  clip time %.3f s  %.2f s (assembly %.3f s, render %.2f s)  -> %s\n", f + 1,
                    options.frames, turntable.clip_time(f), total, assembly, stats.seconds, path.c_str());
        std::fflush(stdout);
    }
    const double seconds = seconds_since(start);
    std::printf("turntable done: %d frames in %.1f s, %.2f s per frame (assembly %.3f s, render %.2f s) -> %s/%s.####.exr\n",
                options.frames, seconds, seconds / options.frames, assembly_total / options.frames,
                render_total / options.frames, out_dir.c_str(), stem.c_str());
    return 0;
}

}  // namespace mstamp::tools
