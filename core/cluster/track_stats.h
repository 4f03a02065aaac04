// Coherence figures of a clustering run: how long clusters live, how often they are born.
#pragma once

#include <cstddef>
#include <vector>

#include "core/tracks.h"

namespace mstamp::core {

/// Per-run figures of cluster tracks (`mstamp report`). A cluster's life is death − birth + 1
/// frames, its grace samples included; a birth is a cluster born after the tracks' first frame.
struct TrackFigures {
    size_t clusters = 0;
    double life_median = 0.0;  ///< frames (the mean of the middle two for an even count)
    double life_mean = 0.0;
    size_t one_frame = 0;            ///< clusters that live one frame
    size_t births = 0;               ///< clusters born after the first frame
    size_t deaths = 0;               ///< clusters that end before the last frame
    size_t live_cluster_frames = 0;  ///< samples over all clusters
    /// births / live_cluster_frames: how often a new id appears per cluster and frame.
    double births_per_live_cluster_frame = 0.0;
    size_t splits = 0, merges = 0;
    size_t grace_samples = 0;  ///< samples marked grace
    double mean_radius = 0.0;  ///< over the samples that are not grace

    /// Per frame of the tracks' range (index 0 = first frame): clusters alive, born, ended
    /// (their last frame), splits born and merges ending there.
    std::vector<int> alive, born, ended, split, merged;
};

/// Computes the figures of `tracks`.
TrackFigures track_figures(const Tracks& tracks);

/// The median of `values` (sorted in place); 0 when empty.
double median_of(std::vector<double>& values);

}  // namespace mstamp::core
