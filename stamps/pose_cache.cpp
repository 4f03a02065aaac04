// The pose cache: hash index over an LRU list, one mutex, poses computed outside the lock.
#include "stamps/pose_cache.h"

namespace mstamp::stamps {

namespace {
inline uint64_t mix(uint64_t h, uint64_t v) {
    // A 64-bit multiply-xorshift step (from splitmix64): cheap and well spread.
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xbf58476d1ce4e5b9ull;
    return h ^ (h >> 31);
}
}  // namespace

size_t PoseCache::KeyHash::operator()(const Key& k) const {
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

PoseCache::PoseCache(size_t budget_bytes) : m_budget(budget_bytes) {}

std::shared_ptr<const core::Mesh> PoseCache::get(const Brush& brush, const PoseKey& pose) {
    const Key key{brush.id(), pose};
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        auto it = m_index.find(key);
        if (it != m_index.end()) {
            ++m_stats.hits;
            m_lru.splice(m_lru.begin(), m_lru, it->second);
            return it->second->mesh;
        }
    }
    auto mesh = std::make_shared<const core::Mesh>(brush.pose(pose));
    const size_t bytes = mesh->memory_bytes();
    std::lock_guard<std::mutex> lock(m_mutex);
    ++m_stats.misses;
    auto it = m_index.find(key);
    if (it != m_index.end()) {
        // Another thread stored this pose meanwhile: everyone shares the first one.
        m_lru.splice(m_lru.begin(), m_lru, it->second);
        return it->second->mesh;
    }
    m_lru.push_front(Entry{key, mesh, bytes});
    m_index.emplace(key, m_lru.begin());
    m_stats.bytes += bytes;
    evict_locked();
    return mesh;
}

void PoseCache::evict_locked() {
    while (m_stats.bytes > m_budget && m_lru.size() > 1) {
        const Entry& last = m_lru.back();
        m_stats.bytes -= last.bytes;
        m_index.erase(last.key);
        m_lru.pop_back();
        ++m_stats.evictions;
    }
}

PoseCacheStats PoseCache::stats() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    PoseCacheStats s = m_stats;
    s.entries = m_lru.size();
    return s;
}

size_t PoseCache::budget_bytes() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    return m_budget;
}

void PoseCache::set_budget_bytes(size_t budget_bytes) {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_budget = budget_bytes;
    evict_locked();
}

void PoseCache::clear() {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_index.clear();
    m_lru.clear();
    m_stats.bytes = 0;
}

}  // namespace mstamp::stamps
