// Built prototypes (Embree BLASes) of brush poses kept across frames, evicted under a budget.
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <unordered_map>

#include "render/prototype.h"
#include "stamps/brush.h"

namespace mstamp::render {

/// A pose of a brush: the brush's process-unique id and its quantised pose key.
struct PrototypeKey {
    uint64_t brush = 0;
    stamps::PoseKey pose;
    bool operator==(const PrototypeKey& o) const { return brush == o.brush && pose == o.pose; }
};

struct PrototypeKeyHash {
    size_t operator()(const PrototypeKey& k) const;
};

/// What one frame did to the cache. `built` + `reused` is the number of distinct poses the
/// frame used; `evicted` counts prototypes dropped at the end of the frame.
struct PrototypeFrameStats {
    size_t built = 0;
    size_t reused = 0;
    size_t evicted = 0;
    size_t entries = 0;  ///< prototypes cached after the frame
    size_t bytes = 0;    ///< their memory (Prototype::memory_bytes)
};

/// Prototypes keyed by pose, kept from frame to frame. A frame brackets its look-ups with
/// begin_frame() and end_frame(); prototypes used by the current frame are never evicted, and
/// at the end of a frame the least recently used others go until the cache fits its budget.
/// Evicted prototypes live on in scenes still holding them. Not thread safe: one assembler
/// drives it (building prototypes in parallel between find and insert is fine).
class PrototypeCache {
public:
    explicit PrototypeCache(size_t budget_bytes = size_t(512) << 20);

    /// Starts a frame: clears the frame's counters.
    void begin_frame();
    /// The cached prototype for `key` (now in use by this frame), or nullptr.
    std::shared_ptr<const Prototype> find(const PrototypeKey& key);
    /// Stores a prototype built for this frame (in use by it); `key` must not be cached.
    void insert(const PrototypeKey& key, std::shared_ptr<const Prototype> prototype);
    /// Ends the frame: evicts over the budget and returns the frame's counts.
    PrototypeFrameStats end_frame();

    size_t budget_bytes() const { return m_budget; }
    size_t entries() const { return m_lru.size(); }
    size_t bytes() const { return m_bytes; }

private:
    struct Entry {
        PrototypeKey key;
        std::shared_ptr<const Prototype> prototype;
        uint64_t last_frame = 0;
    };

    std::list<Entry> m_lru;  // most recently used first
    std::unordered_map<PrototypeKey, std::list<Entry>::iterator, PrototypeKeyHash> m_index;
    size_t m_budget;
    size_t m_bytes = 0;
    uint64_t m_frame = 0;
    PrototypeFrameStats m_stats;
};

}  // namespace mstamp::render
