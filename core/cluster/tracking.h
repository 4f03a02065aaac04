// Space-time clustering of a frame sequence: advection tracking, births, ends, split/merge events.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/cluster/centre_grid.h"
#include "core/cluster/cluster_sums.h"
#include "core/features.h"
#include "core/frame.h"
#include "core/tracks.h"

namespace mstamp::core {

/// Throws mstamp::Error located at `where` unless radius > 0, tolerance in [0, 1),
/// max_velocity > 0, min_points >= 1 and max_velocity_spread (when given) > 0 (all finite).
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
/// With `grace` N > 0 (DESIGN "Coherence over time"): a cluster that would end keeps its id for
/// up to N consecutive frames instead, in grace samples (marked `grace`) that hold whatever
/// points it kept (every one within rmax of its centre, the centre within max_velocity/fps of
/// the last) or none (centre advected by its velocity, radius, normal and features carried);
/// it returns to full samples as soon as it holds min_points within [rmin, rmax] again. After
/// its end, for N more frames, a cluster born within rmax of its advected centre and within
/// max_velocity reach of its last centre takes its id back, the frames between filled with
/// interpolated grace samples without points. Samples that are not grace keep every guarantee
/// above; ids are never given to another cluster. N = 0 is the plain algorithm, byte for byte.
///
/// With `max_velocity_spread` S: a point proposes only to clusters whose mean member velocity
/// at the previous frame lies within S of its velocity, and a cluster also rejects the
/// proposers whose velocity lies farther than S from the mean velocity of those it keeps
/// (after the farthest in space), until its radius, displacement and velocity spread all hold;
/// births are clustered with the same bound (cluster_spatially). Every sample holding points
/// has a velocity spread of at most S. Without S, velocities only advect, as above.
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
        int grace_run;        // consecutive grace samples up to now
        glm::dvec3 point_velocity;  // mean member velocity, units/s
    };
    /// A cluster that ended within the grace window: a cluster born where it would be takes
    /// its id back.
    struct Ended {
        int id;
        int death;
        glm::dvec3 center;    // at death
        glm::dvec3 velocity;  // at death, of the chosen mode
    };

    std::vector<const float*> feature_columns(const FeatureTable& features, const Frame& frame);
    /// The sample of a cluster with these members (in increasing point order); `positions`
    /// may hold their positions already gathered, in the same order.
    ClusterSample make_sample(const Frame& frame, const std::vector<uint32_t>& members,
                              const std::vector<const float*>& columns,
                              const glm::vec3* positions = nullptr) const;
    /// For each newborn (in order), the id of the recently ended cluster it revives, or -1:
    /// pairs within reach are matched nearest first (distance to the ended cluster's advected
    /// centre, then id, then newborn order), each cluster and newborn at most once.
    std::vector<int> match_revivals(const std::vector<ClusterSample>& newborns, int frame);
    /// Continues `track` with `newborn`: grace samples without points fill the frames between
    /// its death and the newborn's frame (centre, radius, velocity, normal and features
    /// interpolated), its merge is forgotten.
    void revive(ClusterTrack& track, ClusterSample newborn);
    void detect_splits(const std::vector<int>& born);
    void detect_merges(const std::vector<int>& ended);
    /// The id of the live cluster whose centre is nearest `p`, closer than max_velocity / fps
    /// (ties to the lower id); -1 when there is none.
    int nearest_live_within_a_step(const glm::dvec3& p) const;

    ClusterParams m_params;
    double m_fps;
    int m_first_frame = 0;
    int m_last_frame = -1;
    bool m_started = false;
    std::vector<std::string> m_feature_names;
    std::vector<ClusterTrack> m_tracks;
    std::vector<Live> m_live;
    std::vector<Ended> m_ended;  // with grace: clusters ended within the last `grace` frames
    CentreGrid m_grid;   // the predicted centres, rebuilt each frame in the same buffers
    ClusterSums m_sums;  // the first proposers' sums, recomputed each frame in the same buffers
};

/// Fills every sample's trajectory_curvature: the curvature (1/units) of the circle through
/// the centres of the previous, this and the next frame; the first and last samples take
/// their neighbour's value; zero for lives shorter than three frames or collinear centres.
void compute_trajectory_curvature(ClusterTrack& track);

}  // namespace mstamp::core
