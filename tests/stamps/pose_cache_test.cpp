// The pose cache: sharing, counters, LRU eviction under a budget, and concurrent use.
#include "stamps/pose_cache.h"

#include <gtest/gtest.h>

#include <thread>

#include "stamps/spring_brush.h"

namespace mstamp::stamps {
namespace {

TEST(PoseCache, SameKeySharesOneMesh) {
    const SpringBrush spring;
    PoseCache cache;
    const auto a = cache.get(spring, spring.key(-1, 0, {}, {5.0}));
    const auto b = cache.get(spring, spring.key(-1, 0, {}, {5.1}));  // quantises to the same key
    const auto c = cache.get(spring, spring.key(-1, 0, {}, {6.0}));
    EXPECT_EQ(a.get(), b.get());
    EXPECT_NE(a.get(), c.get());
    const PoseCacheStats s = cache.stats();
    EXPECT_EQ(s.hits, 1u);
    EXPECT_EQ(s.misses, 2u);
    EXPECT_EQ(s.entries, 2u);
    EXPECT_EQ(s.bytes, a->memory_bytes() + c->memory_bytes());
    // Two brushes of the same kind are different brushes.
    const SpringBrush other;
    EXPECT_NE(cache.get(other, other.key(-1, 0, {}, {5.0})).get(), a.get());
}

TEST(PoseCache, EvictsLeastRecentlyUsedUnderBudget) {
    const SpringBrush spring;
    const size_t one = SpringBrush::build(5, 1, 0, 0).memory_bytes();
    PoseCache cache(2 * one + one / 2);  // room for two 5-coil springs
    const PoseKey ka = spring.key(-1, 0, {}, {5, 1.0}), kb = spring.key(-1, 0, {}, {5, 1.5}),
                  kc = spring.key(-1, 0, {}, {5, 2.0});
    const auto a = cache.get(spring, ka);
    cache.get(spring, kb);
    cache.get(spring, ka);  // a is now the most recent
    cache.get(spring, kc);  // evicts b
    EXPECT_EQ(cache.stats().evictions, 1u);
    EXPECT_EQ(cache.stats().entries, 2u);
    EXPECT_EQ(cache.get(spring, ka).get(), a.get());
    const uint64_t misses = cache.stats().misses;
    cache.get(spring, kb);
    EXPECT_EQ(cache.stats().misses, misses + 1);
    // A pose larger than the whole budget is still returned and kept as the newest.
    cache.set_budget_bytes(1);
    EXPECT_EQ(cache.stats().entries, 1u);
    EXPECT_FALSE(a->positions.empty());  // evicted meshes live on in their holders
    cache.clear();
    EXPECT_EQ(cache.stats().entries, 0u);
    EXPECT_EQ(cache.stats().bytes, 0u);
}

TEST(PoseCache, ConcurrentGetsAgreeOnOneMeshPerKey) {
    const SpringBrush spring;
    PoseCache cache;
    constexpr int kKeys = 12, kThreads = 4, kRounds = 50;
    std::vector<std::vector<const core::Mesh*>> seen(
        kThreads, std::vector<const core::Mesh*>(kKeys, nullptr));
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            for (int r = 0; r < kRounds; ++r)
                for (int k = 0; k < kKeys; ++k) {
                    const int key = (k + t * 5) % kKeys;
                    const auto mesh = cache.get(spring, spring.key(-1, 0, {}, {1.0 + key}));
                    if (!seen[t][key]) seen[t][key] = mesh.get();
                    EXPECT_EQ(seen[t][key], mesh.get());
                }
        });
    for (std::thread& th : threads) th.join();
    for (int k = 0; k < kKeys; ++k)
        for (int t = 1; t < kThreads; ++t) EXPECT_EQ(seen[t][k], seen[0][k]);
    const PoseCacheStats s = cache.stats();
    EXPECT_EQ(s.hits + s.misses, uint64_t(kThreads * kRounds * kKeys));
    EXPECT_GE(s.misses, uint64_t(kKeys));
    EXPECT_EQ(s.entries, size_t(kKeys));
}

}  // namespace
}  // namespace mstamp::stamps
