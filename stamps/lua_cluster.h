// Internal to stamps/lua_*.cpp: the read-only cluster view shaders receive.
#pragma once

#include <utility>
#include <vector>

#include "core/tracks.h"

struct lua_State;

namespace mstamp::stamps {

class LuaSandbox;

namespace lua {

/// What the coherence fields of a cluster view read, per cluster.
struct TrackSummary {
    double usual_count = 0.0;  ///< median member count of the samples not in grace
    int fade_start = 0;        ///< first frame of the grace run it ends in, death + 1 without
};

/// The tracks of one layer with an id → cluster lookup, shared read-only by every thread.
class TrackIndex {
public:
    explicit TrackIndex(const core::Tracks& tracks);
    const core::Tracks& tracks() const { return *m_tracks; }
    /// The cluster with this id, or nullptr.
    const core::ClusterTrack* find(int id) const;
    /// The summary of `track`, which must be one of these tracks.
    const TrackSummary& summary(const core::ClusterTrack& track) const {
        return m_summaries[size_t(&track - m_tracks->clusters.data())];
    }

private:
    const core::Tracks* m_tracks;
    std::vector<std::pair<int, int>> m_by_id;  ///< (id, index) sorted by id
    std::vector<TrackSummary> m_summaries;     ///< parallel to the tracks' clusters
};

/// Registers the cluster and features metatables in the sandbox.
void register_cluster(LuaSandbox& sandbox);

/// Pushes a new cluster view of `track` at `frame` (which may lie outside the life: fields
/// then read the nearest sample, `alive` is false).
void push_cluster(lua_State* L, const TrackIndex& index, const core::ClusterTrack& track, int frame);

/// Points the cluster view at `stack_index` to another cluster and frame, without allocating.
void retarget_cluster(lua_State* L, int stack_index, const core::ClusterTrack& track, int frame);

}  // namespace lua
}  // namespace mstamp::stamps
