// Clustering a whole sequence: features → selection → space-time clustering, frame by frame.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/features.h"
#include "core/selection.h"
#include "core/io/sequence.h"
#include "core/tracks.h"

namespace mstamp::core {

/// Scores every point of one frame from its features (one value per point); used for score
/// scripts, which live above core.
using PointScorer =
    std::function<std::vector<float>(const FeatureTable& features, const Frame& frame)>;

/// What to cluster and how.
struct ClusterJob {
    ClusterParams params;
    std::optional<Rule> rule;  ///< select by rule; neither rule nor scorer: every point
    PointScorer scorer;        ///< select by score >= score_threshold (a score script)
    double score_threshold = 0.5;
    std::vector<std::string> selector_features;  ///< features the scorer reads
    /// Hysteresis (TemporalSelection): the rule or score above decides when a point enters;
    /// it stays while `exit_rule` (or score >= score_exit_threshold) holds, or for `hold` frames.
    std::optional<Rule> exit_rule;
    std::optional<double> score_exit_threshold;
    int hold = 0;
    std::string labels_dir;       ///< when set, one labels PLY per frame is written there
    std::string progress_label = "cluster";
};

/// Counts that summarise a run, for the command line's last line.
struct ClusterSummary {
    size_t clusters = 0, births = 0, deaths = 0, splits = 0, merges = 0;
    size_t selected_points = 0;  ///< summed over frames
    double mean_radius = 0.0;
    double seconds = 0.0;
};

/// The features each cluster sample averages for a frame like `frame`: speed, age,
/// curvature (meshes) and every attribute. Positions, velocities, normals, frame and time
/// are not repeated: samples carry centre, velocities, normal and frame already.
std::vector<std::string> averaged_features(const Frame& frame);

/// Clusters every frame of `seq` in order. Every frame must be present. Throws mstamp::Error
/// naming the frame's file on bad data, a rule naming an unknown feature, an exit rule or hold
/// without an enter rule or score, or when no point is selected in any frame. Deterministic for
/// any thread count.
Tracks cluster_sequence(Sequence& seq, const ClusterJob& job, ClusterSummary* summary = nullptr);

/// The labels file of `frame` in `dir`: dir/labels.NNNN.ply.
std::string labels_path(const std::string& dir, int frame);

/// Counts births, deaths, splits, merges and the mean radius of `tracks`.
ClusterSummary summarize(const Tracks& tracks);

}  // namespace mstamp::core
