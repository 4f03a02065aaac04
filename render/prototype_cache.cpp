// The prototype cache: hash index over an LRU list, eviction at frame ends.
#include "render/prototype_cache.h"

#include "core/error.h"

namespace mstamp::render {

namespace {
inline uint64_t mix(uint64_t h, uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xbf58476d1ce4e5b9ull;
    return h ^ (h >> 31);
}
}  // namespace

size_t PrototypeKeyHash::operator()(const PrototypeKey& k) const {
    uint64_t h = mix(k.brush, uint64_t(uint32_t(k.pose.clip)));
    h = mix(h, uint64_t(k.pose.time_step));
    for (int32_t p : k.pose.params) h = mix(h, uint64_t(uint32_t(p)));
    h = mix(h, uint64_t(uint32_t(k.pose.blend_clip)));
    h = mix(h, uint64_t(k.pose.blend_time_step));
    h = mix(h, uint64_t(uint32_t(k.pose.blend_weight)));
    for (size_t i = 0; i < k.pose.morph_target.size(); ++i)
        h = mix(h, uint64_t(uint32_t(k.pose.morph_target[i])) << 32 | uint32_t(k.pose.morph_weight[i]));
    return size_t(h);
}

PrototypeCache::PrototypeCache(size_t budget_bytes) : m_budget(budget_bytes) {}

void PrototypeCache::begin_frame() {
    ++m_frame;
    m_stats = PrototypeFrameStats{};
}

std::shared_ptr<const Prototype> PrototypeCache::find(const PrototypeKey& key) {
    auto it = m_index.find(key);
    if (it == m_index.end()) return nullptr;
    Entry& e = *it->second;
    if (e.last_frame != m_frame) {
        ++m_stats.reused;
        e.last_frame = m_frame;
    }
    m_lru.splice(m_lru.begin(), m_lru, it->second);
    return e.prototype;
}

void PrototypeCache::insert(const PrototypeKey& key, std::shared_ptr<const Prototype> prototype) {
    MSTAMP_CHECK(prototype != nullptr);
    MSTAMP_CHECK(m_index.find(key) == m_index.end());
    m_bytes += prototype->memory_bytes();
    m_lru.push_front(Entry{key, std::move(prototype), m_frame});
    m_index.emplace(key, m_lru.begin());
    ++m_stats.built;
}

PrototypeFrameStats PrototypeCache::end_frame() {
    // Walk from the least recently used end; entries of this frame are all at the front.
    while (m_bytes > m_budget && !m_lru.empty() && m_lru.back().last_frame != m_frame) {
        m_bytes -= m_lru.back().prototype->memory_bytes();
        m_index.erase(m_lru.back().key);
        m_lru.pop_back();
        ++m_stats.evicted;
    }
    m_stats.entries = m_lru.size();
    m_stats.bytes = m_bytes;
    return m_stats;
}

}  // namespace mstamp::render
