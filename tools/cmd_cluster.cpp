// mstamp cluster: space-time clustering of a sequence (or of a scene's layers) into tracks.
#include <cstdio>
#include <string>
#include <vector>

#include "core/cluster/cluster_sequence.h"
#include "core/error.h"
#include "core/selection.h"
#include "core/io/sequence.h"
#include "core/cluster/tracking.h"
#include "core/io/tracks_io.h"
#include "scenes/pipeline.h"
#include "scenes/scene_desc.h"
#include "tools/commands.h"
#include "tools/scene_input.h"

namespace mstamp::tools {

const char* const kClusterHelp =
    "usage: mstamp cluster SCENE [--frames A-B] [--layer NAME] [--set POINTER=VALUE]... --out "
    "tracks.json\n"
    "                      [--labels DIR]\n"
    "       mstamp cluster --input PATTERN --radius R --tolerance T --max-velocity V\n"
    "                      [--velocity points|cluster] [--min-points N] [--grace N]\n"
    "                      [--select RULE [--select-exit RULE] [--hold N]]\n"
    "                      [--frames A-B] [--fps F] --out tracks.json [--labels DIR]\n\n"
    "Clusters the selected points of an animation into clusters of radius R(1-T)..R(1+T) that\n"
    "follow the motion at most V units/s, and writes their tracks (mstamp.tracks/1).\n\n"
    "From a scene: every layer (or --layer NAME) is clustered with its own selection and\n"
    "parameters; with several layers each gets its own file, tracks.LAYER.json.\n\n"
    "Standalone: PATTERN names the sequence (water.####.ply, cloth.%04d.obj, anim.glb).\n"
    "--velocity picks how clusters are advected: the mean velocity of their points (default)\n"
    "or their own finite-difference velocity (for wrinkles). --min-points ends clusters with\n"
    "fewer members (default 1). --select keeps the points a rule selects, e.g.\n"
    "'P.y>0.4,speed<=2' (comma: all must hold; '|': any) or a JSON rule. With --select-exit\n"
    "RULE a selected point stays selected while that looser rule holds; with --hold N it stays\n"
    "for N frames after --select last held (hysteresis on noisy data). --grace N lets a cluster\n"
    "keep its id through a dip of up to N frames (below the minimum radius or point count, or\n"
    "without points; such samples are marked \"grace\") and a cluster born where one ended in\n"
    "the last N frames take its id back (default 0: off). --fps sets the frame rate (default "
    "24).\n\n"
    "--labels DIR writes DIR/labels.NNNN.ply per frame: every input point in input order with\n"
    "its position and an int `cluster` property (its cluster id or -1). Each sample records\n"
    "the mean speed, age, curvature (meshes) and every attribute of its points.\n";

namespace {

void print_summary(const std::string& out, const core::Tracks& tracks, const core::ClusterSummary& s) {
    std::printf("%s: %zu clusters over frames %d-%d: %zu births, %zu deaths, %zu splits, %zu merges, "
                "mean radius %.4g, %.2fs\n",
                out.c_str(), s.clusters, tracks.first_frame, tracks.last_frame, s.births, s.deaths, s.splits,
                s.merges, s.mean_radius, s.seconds);
}

int cluster_scene(Args& args, const std::string& scene_path) {
    const auto range = args.frame_range("frames");
    const std::string out = args.require("out");
    const std::optional<std::string> only = args.get("layer");
    const std::optional<std::string> labels = args.get("labels");
    const std::vector<std::string> overrides = args.all("set");
    args.finish(1);
    const scenes::SceneDesc scene = load_scene_with_warnings(scene_path, overrides);
    bool found = !only;
    for (size_t i = 0; i < scene.layers.size(); ++i) {
        const scenes::LayerDesc& layer = scene.layers[i];
        if (only && layer.name != *only) continue;
        found = true;
        ensure_scene_input(scene, scenes::frame_range(scene, range));
        core::Sequence input = scenes::open_input(scene, scenes::frame_range(scene, range));
        const std::string labels_dir =
            labels ? (scene.layers.size() == 1 ? *labels : *labels + "/" + layer.name) : std::string();
        core::ClusterSummary summary;
        const core::Tracks tracks = scenes::cluster_layer(layer, input, labels_dir, &summary);
        const std::string path = only ? out : scenes::layer_tracks_path(out, scene, i);
        core::write_tracks(path, tracks);
        print_summary(path, tracks, summary);
    }
    if (!found) args.fail("the scene has no layer named '" + *only + "'");
    return 0;
}

int cluster_input(Args& args) {
    const std::string input = args.require("input");
    core::ClusterJob job;
    auto required_number = [&](const std::string& name) {
        const std::optional<double> v = args.number(name);
        if (!v) args.fail("missing --" + name);
        return *v;
    };
    job.params.radius = required_number("radius");
    job.params.tolerance = required_number("tolerance");
    job.params.max_velocity = required_number("max-velocity");
    const std::string mode = args.get("velocity").value_or("points");
    if (mode == "points") job.params.velocity = core::VelocityMode::Points;
    else if (mode == "cluster") job.params.velocity = core::VelocityMode::Cluster;
    else args.fail("--velocity expects points or cluster, got '" + mode + "'");
    job.params.min_points = args.integer("min-points", 1);
    job.params.grace = args.integer("grace", 0);
    if (job.params.grace < 0) args.fail("--grace must be >= 0 frames");
    if (auto rule = args.get("select")) job.rule = core::parse_rule(*rule, "--select");
    if (auto rule = args.get("select-exit")) {
        if (!job.rule) args.fail("--select-exit needs --select (the rule a point enters by)");
        job.exit_rule = core::parse_rule(*rule, "--select-exit");
    }
    job.hold = args.integer("hold", 0);
    if (job.hold < 0) args.fail("--hold must be >= 0 frames");
    if (job.hold > 0 && !job.rule) args.fail("--hold needs --select (the rule a point enters by)");
    const double fps = args.number("fps", 24.0);
    const auto range = args.frame_range("frames");
    const std::string out = args.require("out");
    job.labels_dir = args.get("labels").value_or("");
    args.finish(0);
    core::validate_cluster_params(job.params, "mstamp cluster");
    if (!(fps > 0.0)) args.fail("--fps must be > 0");

    core::SequenceOptions options;
    options.fps = fps;
    if (range) {
        options.first = range->first;
        options.last = range->second;
    }
    core::Sequence seq = core::Sequence::open(input, options);
    core::ClusterSummary summary;
    const core::Tracks tracks = core::cluster_sequence(seq, job, &summary);
    core::write_tracks(out, tracks);
    print_summary(out, tracks, summary);
    return 0;
}

}  // namespace

int run_cluster(Args& args) {
    if (!args.positional().empty()) return cluster_scene(args, args.positional(0, "SCENE"));
    return cluster_input(args);
}

}  // namespace mstamp::tools
