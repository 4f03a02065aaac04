// Internal to stamps/lua_*.cpp: the read-only cluster view shaders receive.
#pragma once

#include <glm/vec3.hpp>
#include <memory>
#include <string>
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

class LayerDirectory;

/// The tracks of one layer with an id → cluster lookup and, built on first use, a per-frame
/// index of the cluster centres for neighbour queries. One per shader runtime (thread).
class TrackIndex {
public:
  explicit TrackIndex(const core::Tracks& tracks, const LayerDirectory* directory = nullptr);
  const core::Tracks& tracks() const { return *m_tracks; }
  /// The cluster with this id, or nullptr.
  const core::ClusterTrack* find(int id) const;
  /// The summary of `track`, which must be one of these tracks.
  const TrackSummary& summary(const core::ClusterTrack& track) const {
      return m_summaries[size_t(&track - m_tracks->clusters.data())];
    }
    /// The clusters alive at `frame` whose centre lies within `radius` of `center`, `self`
    /// excluded, nearest first (equal distances by id). Identical for any thread count.
    void neighbours(int frame, const glm::vec3& center, double radius,
                    const core::ClusterTrack* self,
                    std::vector<const core::ClusterTrack*>* out) const;
    /// The layers a shader can look at (its own first), or nullptr.
    const LayerDirectory* directory() const { return m_directory; }

  private:
    struct Centre {
        float x, y, z;
        uint32_t cluster;  ///< index in the tracks' clusters
    };
    const core::Tracks* m_tracks;
    const LayerDirectory* m_directory;
    std::vector<std::pair<int, int>> m_by_id;  ///< (id, index) sorted by id
    std::vector<TrackSummary> m_summaries;     ///< parallel to the tracks' clusters
    // Per frame of the tracks' range: the centres of the clusters alive there, sorted by x.
    mutable std::vector<std::vector<Centre>> m_centres;
    mutable bool m_centres_ready = false;
};

/// The layers of one stamp run, by name, for `cluster:neighbours_in(layer, radius)`: each
/// layer's TrackIndex is made on first use. Owned by one shader runtime.
class LayerDirectory {
  public:
    /// `layers`: (name, tracks) of every layer of the run; `own` is the runtime's layer.
    LayerDirectory(std::vector<std::pair<std::string, const core::Tracks*>> layers,
                   const std::string& own);
    /// The index of the layer named `name`, or nullptr.
    const TrackIndex* find(const std::string& name) const;
    /// The runtime's own layer.
    const TrackIndex& own() const { return *m_indexes[m_own]; }
    /// "fish, birds": the layer names, for messages.
    std::string names() const;

  private:
    std::vector<std::pair<std::string, const core::Tracks*>> m_layers;
    mutable std::vector<std::unique_ptr<TrackIndex>> m_indexes;
    size_t m_own = 0;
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
