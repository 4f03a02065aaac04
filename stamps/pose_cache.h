// A thread-safe cache of posed brush meshes, keyed by brush and quantised pose, LRU-evicted
// under a memory budget.
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "core/mesh.h"
#include "stamps/brush.h"

namespace mstamp::stamps {

/// Counters of a pose cache.
struct PoseCacheStats {
    uint64_t hits = 0;
    uint64_t misses = 0;  ///< poses computed
    uint64_t evictions = 0;
    size_t entries = 0;
    size_t bytes = 0;  ///< memory charged for the cached meshes
};

/// Shares one mesh among every stamp in the same pose. `get` returns the same object for the
/// same (brush, key) while it stays cached; evicted meshes live on in whoever still holds them.
/// All methods are thread safe; poses are computed outside the lock, so two threads missing
/// the same key at once both compute it and both receive the first one stored.
class PoseCache {
  public:
    /// `budget_bytes`: least recently used poses are evicted once the cached meshes exceed it
    /// (the newest pose always stays, even if it alone is larger).
    explicit PoseCache(size_t budget_bytes = size_t(256) << 20);

    /// The mesh for `key` of `brush`, posing it on a miss.
    std::shared_ptr<const core::Mesh> get(const Brush& brush, const PoseKey& key);

    PoseCacheStats stats() const;
    size_t budget_bytes() const;
    void set_budget_bytes(size_t budget_bytes);
    /// Drops every cached pose (counters are kept).
    void clear();

  private:
    struct Key {
        uint64_t brush = 0;
        PoseKey pose;
        bool operator==(const Key& o) const { return brush == o.brush && pose == o.pose; }
    };
    struct KeyHash {
        size_t operator()(const Key& k) const;
    };
    struct Entry {
        Key key;
        std::shared_ptr<const core::Mesh> mesh;
        size_t bytes = 0;
    };

    void evict_locked();

    mutable std::mutex m_mutex;
    std::list<Entry> m_lru;  // most recently used first
    std::unordered_map<Key, std::list<Entry>::iterator, KeyHash> m_index;
    size_t m_budget;
    PoseCacheStats m_stats;
};

}  // namespace mstamp::stamps
