// ReadAhead: items in order at any depth, errors at their own index, bounded work ahead.
#include "core/read_ahead.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace mstamp::core {
namespace {

class ReadAheadDepth : public ::testing::TestWithParam<size_t> {};

TEST_P(ReadAheadDepth, ItemsComeInOrderFromAStatefulProducer) {
    int calls = 0;  // the producer keeps state: it must see the indices in order
    ReadAhead<std::vector<int>> ahead(3, 40, GetParam(), [&](int i) {
        EXPECT_EQ(i, 3 + calls);
        ++calls;
        return std::vector<int>(size_t(i), i);
    });
    for (int i = 3; i <= 40; ++i) {
        const std::vector<int> v = ahead.next();
        ASSERT_EQ(v.size(), size_t(i));
        EXPECT_EQ(v.front(), i);
    }
}

TEST_P(ReadAheadDepth, AnErrorComesAtItsOwnIndexAndStopsProduction) {
    std::atomic<int> made{0};
    ReadAhead<int> ahead(0, 9, GetParam(), [&](int i) {
        if (i == 4) throw std::runtime_error("frame 4 is broken");
        ++made;
        return i * 10;
    });
    for (int i = 0; i < 4; ++i) EXPECT_EQ(ahead.next(), i * 10);
    try {
        ahead.next();
        FAIL() << "no error for item 4";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), "frame 4 is broken");
    }
    EXPECT_EQ(made.load(), 4);  // nothing after the broken item was produced
}

INSTANTIATE_TEST_SUITE_P(Depths, ReadAheadDepth, ::testing::Values(size_t(0), size_t(1), size_t(3)));

TEST(ReadAhead, ProducesAtMostDepthAheadOfTheConsumer) {
    std::atomic<int> made{0};
    ReadAhead<int> ahead(0, 99, 2, [&](int i) {
        ++made;
        return i;
    });
    EXPECT_EQ(ahead.next(), 0);
    // The producer fills the two places ahead (waiting for it, however loaded the machine)...
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (made.load() < 3 && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_EQ(made.load(), 3);
    // ...and then waits: one handed over, two ready, none more.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(made.load(), 3);
}

TEST(ReadAhead, StopsCleanlyWhenTheConsumerLeavesEarly) {
    std::atomic<int> made{0};
    {
        ReadAhead<int> ahead(0, 1000000, 2, [&](int i) {
            ++made;
            return i;
        });
        EXPECT_EQ(ahead.next(), 0);
    }
    EXPECT_LT(made.load(), 10);
}

TEST(Recycler, KeepsUpToItsCapacityAndGivesNewItemsWhenEmpty) {
    Recycler<std::vector<int>> spent(2);
    EXPECT_TRUE(spent.take().empty());
    for (int i = 1; i <= 3; ++i) spent.give(std::vector<int>(size_t(i), i));
    // The third was let go: the two kept come back, last given first, then new ones.
    EXPECT_EQ(spent.take(), std::vector<int>(2, 2));
    EXPECT_EQ(spent.take(), std::vector<int>(1, 1));
    EXPECT_TRUE(spent.take().empty());
}

// The way cluster_sequence and `mstamp info` use it: the consumer gives back what it is done
// with while the producer thread takes; every item arrives, in order, and values never leak.
TEST(Recycler, FeedsAReadAheadProducer) {
    Recycler<std::vector<int>> spent(2);
    {
        ReadAhead<std::vector<int>> ahead(0, 199, 2, [&](int i) {
            std::vector<int> v = spent.take();
            v.assign(size_t(i % 7) + 1, i);
            return v;
        });
        for (int i = 0; i < 200; ++i) {
            std::vector<int> v = ahead.next();
            ASSERT_EQ(v, std::vector<int>(size_t(i % 7) + 1, i));
            spent.give(std::move(v));
        }
    }
}

}  // namespace
}  // namespace mstamp::core
