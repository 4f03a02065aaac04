// mstamp cluster: space-time clustering of a point or mesh sequence into tracks.json.
#include <cstdio>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/features.h"
#include "core/frame_pattern.h"
#include "core/ply_io.h"
#include "core/progress.h"
#include "core/sequence.h"
#include "core/tracking.h"
#include "core/tracks_io.h"
#include "tools/commands.h"

namespace mstamp::tools {

const char* const kClusterHelp =
    "usage: mstamp cluster --input PATTERN --radius R --tolerance T --max-velocity V\n"
    "                      [--velocity points|cluster] [--min-points N] [--frames A-B]\n"
    "                      [--fps F] --out tracks.json [--labels DIR] [--threads N]\n\n"
    "Clusters every point of the sequence named by PATTERN (water.####.ply, cloth.%04d.obj)\n"
    "into clusters of radius R(1-T)..R(1+T) that follow the motion at most V units/s, and\n"
    "writes their tracks (mstamp.tracks/1). --velocity picks how clusters are advected: the\n"
    "mean velocity of their points (default) or their own finite-difference velocity (for\n"
    "wrinkles). --min-points ends clusters with fewer members (default 1). --fps sets the\n"
    "frame rate (default 24). --labels DIR writes DIR/labels.NNNN.ply per frame: every input\n"
    "point in input order with its position and an int `cluster` property (id or -1).\n"
    "Each sample records the mean of every float attribute of the input.\n";

namespace {

/// The feature columns clustering averages: every float attribute of the frame.
core::FeatureTable attribute_features(const core::Frame& frame, double fps) {
    core::FeatureTable t;
    t.frame = frame.frame;
    t.time_seconds = frame.frame / fps;
    t.point_count = frame.size();
    t.columns = frame.attributes;
    return t;
}

std::string labels_path(const std::string& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "labels.%04d.ply", frame);
    return dir + "/" + name;
}

}  // namespace

int run_cluster(Args& args) {
    if (!args.positional().empty())
        args.fail(
            "the scene form (mstamp cluster SCENE) needs the scene loader, which is not built yet; "
            "use --input PATTERN");
    const std::string input = args.require("input");
    core::ClusterParams params;
    auto required_number = [&](const std::string& name) {
        const std::optional<double> v = args.number(name);
        if (!v) args.fail("missing --" + name);
        return *v;
    };
    params.radius = required_number("radius");
    params.tolerance = required_number("tolerance");
    params.max_velocity = required_number("max-velocity");
    const std::string mode = args.get("velocity").value_or("points");
    if (mode == "points")
        params.velocity = core::VelocityMode::Points;
    else if (mode == "cluster")
        params.velocity = core::VelocityMode::Cluster;
    else
        args.fail("--velocity expects points or cluster, got '" + mode + "'");
    params.min_points = args.integer("min-points", 1);
    const double fps = args.number("fps", 24.0);
    const auto range = args.frame_range("frames");
    const std::string out = args.require("out");
    const std::optional<std::string> labels_dir = args.get("labels");
    args.finish(0);
    core::validate_cluster_params(params, "mstamp cluster");
    if (!(fps > 0.0)) args.fail("--fps must be > 0");

    core::SequenceOptions options;
    options.fps = fps;
    if (range) {
        options.first = range->first;
        options.last = range->second;
    }
    core::Sequence seq = core::Sequence::open(input, options);
    const std::vector<int> missing = seq.missing_frames();
    if (!missing.empty())
        throw Error(seq.where(missing.front()), std::to_string(missing.size()) +
                                                    " frame(s) missing from the sequence, first " +
                                                    std::to_string(missing.front()));
    if (labels_dir) core::make_directories(*labels_dir);

    core::SpaceTimeClustering clustering(params, fps);
    core::Progress progress("cluster", seq.frame_count());
    size_t selected_total = 0;
    for (int f = seq.first_frame(); f <= seq.last_frame(); ++f) {
        const core::Frame frame = seq.frame(f);
        selected_total += frame.size();
        std::vector<int32_t> labels;
        try {
            labels = clustering.add_frame(frame, {}, attribute_features(frame, fps));
        } catch (const Error& e) {
            rethrow_with_context(e, seq.where(f));
        }
        if (labels_dir) {
            core::Frame out_frame;
            out_frame.frame = f;
            out_frame.positions = frame.positions;
            core::PlyWriteOptions ply;
            ply.int_channels.push_back({"cluster", std::move(labels)});
            core::write_ply(labels_path(*labels_dir, f), out_frame, ply);
        }
        progress.advance();
    }
    progress.finish();
    if (selected_total == 0)
        throw Error(input, "no point is selected in any frame; nothing to cluster");
    const core::Tracks tracks = clustering.finish();
    core::write_tracks(out, tracks);

    size_t births = 0, deaths = 0, splits = 0, merges = 0, samples = 0;
    double radius_sum = 0.0;
    for (const core::ClusterTrack& t : tracks.clusters) {
        births += t.birth > tracks.first_frame;
        deaths += t.death < tracks.last_frame;
        splits += t.split_from.has_value();
        merges += t.merge_into.has_value();
        for (const core::ClusterSample& s : t.samples) radius_sum += double(s.radius);
        samples += t.samples.size();
    }
    std::printf(
        "%s: %zu clusters over frames %d-%d: %zu births, %zu deaths, %zu splits, %zu merges, "
        "mean radius %.4g, %.2fs\n",
        out.c_str(), tracks.clusters.size(), tracks.first_frame, tracks.last_frame, births, deaths,
        splits, merges, samples ? radius_sum / double(samples) : 0.0, progress.elapsed_seconds());
    return 0;
}

}  // namespace mstamp::tools
