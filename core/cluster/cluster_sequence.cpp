// The per-frame clustering driver shared by `mstamp cluster` and the scene pipeline.
#include "core/cluster/cluster_sequence.h"

#include <algorithm>
#include <cstdio>

#include <tbb/global_control.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/io/ply_io.h"
#include "core/progress.h"
#include "core/read_ahead.h"
#include "core/temporal_selection.h"
#include "core/cluster/track_stats.h"
#include "core/cluster/tracking.h"

namespace mstamp::core {

namespace {

/// One frame made ready for clustering: read, with velocities, features and rule selection.
struct PreparedFrame {
    Frame frame;
    FeatureTable table;     // every requested feature (kept for a score script only)
    FeatureTable averaged;  // the columns clusters average
    std::vector<uint8_t> mask, exit;
};

void add_unique(std::vector<std::string>& names, const std::string& name) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
}

}  // namespace

std::vector<std::string> averaged_features(const Frame& frame) {
    std::vector<std::string> names = {"speed", "age"};
    if (frame.is_mesh()) names.push_back("curvature");
    for (const Attribute& a : frame.attributes) add_unique(names, a.name);
    return names;
}

std::string labels_path(const std::string& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "labels.%04d.ply", frame);
    return dir + "/" + name;
}

ClusterSummary summarize(const Tracks& tracks) {
    const TrackFigures f = track_figures(tracks);
    ClusterSummary s;
    s.clusters = f.clusters;
    s.births = f.births;
    s.deaths = f.deaths;
    s.splits = f.splits;
    s.merges = f.merges;
    s.mean_radius = f.mean_radius;
    return s;
}

Tracks cluster_sequence(Sequence& seq, const ClusterJob& job, ClusterSummary* summary) {
    const std::vector<int> missing = seq.missing_frames();
    if (!missing.empty())
        throw Error(seq.where(missing.front()), std::to_string(missing.size()) +
                                                    " frame(s) missing from the sequence, first " +
                                                    std::to_string(missing.front()));
    if (!job.labels_dir.empty()) make_directories(job.labels_dir);
    const bool selects = job.rule || job.scorer;
    if (!selects && (job.exit_rule || job.score_exit_threshold || job.hold != 0))
        throw Error("selection", "an exit rule or hold needs an enter rule or score to hold");
    if (job.exit_rule && job.score_exit_threshold)
        throw Error("selection", "give an exit rule or an exit score threshold, not both");
    HoldParams hold_params;
    hold_params.has_exit = job.exit_rule.has_value() || job.score_exit_threshold.has_value();
    hold_params.hold = job.hold;
    TemporalSelection temporal(hold_params);

    SpaceTimeClustering clustering(job.params, seq.fps());
    Progress progress(job.progress_label, seq.frame_count());

    // Reading a frame, deriving its velocities, its features and rule selection run on another
    // thread, a few frames ahead, while this one clusters the frame before: these steps see the
    // frames one at a time in order, as before, so results do not change. What this thread
    // keeps for itself: the score script (shader state), hysteresis and clustering.
    std::optional<FeatureExtractor> extractor;
    std::vector<std::string> averaged;
    // Frames clustered already go back to the reading thread, whose reader refills their
    // memory instead of allocating and zeroing a frame's worth of fresh pages each time.
    Recycler<Frame> spent(2);
    // Likewise the feature columns, once clustering has read them.
    Recycler<FeatureTable> spent_tables(2);
    auto prepare = [&](int f) {
        PreparedFrame p;
        p.frame = seq.frame(f, spent.take());
        const Frame& frame = p.frame;
        const std::string where = seq.where(f);
        if (job.params.max_velocity_spread && !seq.has_velocities(f))
            throw Error(where, "the frame has no velocities (no velocity attribute and no "
                               "neighbouring frame to derive them from), which "
                               "max_velocity_spread needs");
        if (!extractor) {
            // The first frame fixes the columns: averaged features plus what selection reads.
            averaged = averaged_features(frame);
            std::vector<std::string> names = averaged;
            std::vector<std::string> available = standard_feature_names();
            for (const Attribute& a : frame.attributes) available.push_back(a.name);
            for (const std::optional<Rule>* r : {&job.rule, &job.exit_rule}) {
                if (!*r) continue;
                check_rule_features(**r, available);
                for (const std::string& n : rule_features(**r)) add_unique(names, n);
            }
            for (const std::string& n : job.selector_features) add_unique(names, n);
            extractor.emplace(seq.fps(), names);
        }
        try {
            p.table = extractor->extract(frame, where, spent_tables.take());
            if (job.rule) {
                p.mask = evaluate_rule(*job.rule, p.table);
                if (job.exit_rule) p.exit = evaluate_rule(*job.exit_rule, p.table);
            }
            p.averaged.frame = p.table.frame;
            p.averaged.time_seconds = p.table.time_seconds;
            p.averaged.point_count = p.table.point_count;
            // Only a score script reads the table later: without one, its columns move.
            for (const std::string& n : averaged)
                for (Attribute& c : p.table.columns) {
                    if (c.name != n) continue;
                    if (job.scorer) p.averaged.columns.push_back(c);
                    else p.averaged.columns.push_back(std::move(c));
                    break;
                }
            if (!job.scorer) p.table.columns.clear();
        } catch (const Error& e) {
            if (e.where().find(where) != std::string::npos) throw;
            rethrow_with_context(e, where);
        }
        return p;
    };
    // One thread asked for (--threads 1): everything on this one, in the same order.
    const size_t depth =
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism) > 1 ? 2 : 0;
    ReadAhead<PreparedFrame> frames(seq.first_frame(), seq.last_frame(), depth, prepare);

    size_t selected_total = 0;
    for (int f = seq.first_frame(); f <= seq.last_frame(); ++f) {
        PreparedFrame p = frames.next();
        const Frame& frame = p.frame;
        const std::string where = seq.where(f);
        std::vector<int32_t> labels;
        try {
            std::vector<uint8_t>& mask = p.mask;
            if (!job.rule && job.scorer) {
                const std::vector<float> scores = job.scorer(p.table, frame);
                mask = select_by_score(scores, job.score_threshold);
                if (job.score_exit_threshold) p.exit = select_by_score(scores, *job.score_exit_threshold);
            }
            if (!hold_params.is_plain()) mask = temporal.apply(frame, mask, p.exit);
            selected_total += mask.empty() ? frame.size() : selected_count(mask);
            labels = clustering.add_frame(frame, mask, p.averaged);
        } catch (const Error& e) {
            if (e.where().find(where) != std::string::npos) throw;
            rethrow_with_context(e, where);
        }
        if (!job.labels_dir.empty()) {
            Frame out;
            out.frame = f;
            out.positions = std::move(p.frame.positions);
            PlyWriteOptions ply;
            ply.int_channels.push_back({"cluster", std::move(labels)});
            write_ply(labels_path(job.labels_dir, f), out, ply);
        }
        spent.give(std::move(p.frame));
        for (Attribute& c : p.table.columns) p.averaged.columns.push_back(std::move(c));
        spent_tables.give(std::move(p.averaged));
        progress.advance();
    }
    progress.finish();
    if (selected_total == 0)
        throw Error(seq.where(seq.first_frame()), "no point is selected in any frame; nothing to cluster");
    Tracks tracks = clustering.finish();
    if (summary) {
        *summary = summarize(tracks);
        summary->selected_points = selected_total;
        summary->seconds = progress.elapsed_seconds();
    }
    return tracks;
}

}  // namespace mstamp::core
