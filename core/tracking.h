// Space-time clustering of a frame sequence: advection tracking, births, ends, split/merge events.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/centre_grid.h"
#include "core/cluster_sums.h"
#include "core/features.h"
#include "core/frame.h"
#include "core/tracks.h"

namespace mstamp::core {

/// Throws mstamp::Error located at `where` unless radius > 0, tolerance in [0, 1),
/// max_velocity > 0 and min_points >= 1 (all finite).
void validate_cluster_params(const ClusterParams& params, const std::string& where);

/// Clusters an animation one frame at a time (paper §4.2, DESIGN "Space-time clustering").
/// The first frame is clustered spatially; at each next frame every live cluster's centre is
/// predicted by its velocity (clamped to max_velocity), every selected point proposes to the
/// live clusters whose predicted centre lies within rmax, nearest first, and each cluster keeps
/// its nearest proposers while its radius stays within rmax and its centre moves at most
/// max_velocity/fps, rejecting the farthest otherwise (a rejected point proposes to its next
/// cluster). A cluster left below rmin or min_points ends; leftover points are clustered
/// spatially and born as new clusters, marked `split_from` when their backtracked centre lies
/// within max_velocity/fps of a cluster of the previous frame; an ended cluster whose advected
/// centre lies within max_velocity/fps of a cluster of the next frame is marked `merge_into`.
///
/// Memory holds the tracks and one frame's working set. Results (tracks and labels) are
/// identical for any thread count.
class SpaceTimeClustering {
  public:
    /// `params` must pass validate_cluster_params; `fps` > 0.
    SpaceTimeClustering(const ClusterParams& params, double fps);

    /// Clusters the next frame. Frame numbers must follow each other by one. `selected` holds
    /// one entry per point (non-zero = the point takes part) or is empty (every point takes
    /// part); `features` holds one value per point in each column, the same column names in
    /// every frame (the first frame fixes them). The frame must carry velocities. Returns the
    /// label of every point: its cluster id, or -1. Throws mstamp::Error on inconsistent input.
    std::vector<int32_t> add_frame(const Frame& frame, const std::vector<uint8_t>& selected,
                                   const FeatureTable& features);

    /// Ends the clusters still alive and returns every track, ordered by id, with the
    /// trajectory curvature of each sample filled in.
    Tracks finish();

    /// Clusters alive after the last added frame.
    size_t live_count() const { return m_live.size(); }

  private:
    struct Live {
        int id;
        glm::dvec3 center;
        glm::dvec3 velocity;  // of the chosen mode, units/s
    };

    std::vector<const float*> feature_columns(const FeatureTable& features, const Frame& frame);
    /// The sample of a cluster with these members (in increasing point order); `positions`
    /// may hold their positions already gathered, in the same order.
    ClusterSample make_sample(const Frame& frame, const std::vector<uint32_t>& members,
                              const std::vector<const float*>& columns,
                              const glm::vec3* positions = nullptr) const;
    void detect_splits(const std::vector<int>& born, int frame);
    void detect_merges(const std::vector<int>& ended, int frame);

    ClusterParams m_params;
    double m_fps;
    int m_first_frame = 0;
    int m_last_frame = -1;
    bool m_started = false;
    std::vector<std::string> m_feature_names;
    std::vector<ClusterTrack> m_tracks;
    std::vector<Live> m_live;
    CentreGrid m_grid;   // the predicted centres, rebuilt each frame in the same buffers
    ClusterSums m_sums;  // the first proposers' sums, recomputed each frame in the same buffers
};

/// Fills every sample's trajectory_curvature: the curvature (1/units) of the circle through
/// the centres of the previous, this and the next frame; the first and last samples take
/// their neighbour's value; zero for lives shorter than three frames or collinear centres.
void compute_trajectory_curvature(ClusterTrack& track);

}  // namespace mstamp::core
