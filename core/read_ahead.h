// Producing the items of a sequence on another thread, a bounded number ahead of their use.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace mstamp::core {

/// Calls `produce(i)` for i = first, first + 1, ..., last, in that order, on one other thread,
/// at most `depth` results ahead of the consumer; next() hands them over in the same order.
/// What `produce` throws for an index is rethrown by the next() that would have returned it,
/// and nothing after it is produced. With depth 0 every item is produced inside next(), on the
/// calling thread. Results never depend on the depth: only when an item is made changes.
/// `produce` runs on one thread at a time, so it may keep state (a sequence's frame cache, a
/// feature extractor fed in frame order).
template <typename T>
class ReadAhead {
public:
    ReadAhead(int first, int last, size_t depth, std::function<T(int)> produce)
        : m_produce(std::move(produce)), m_next_to_make(first), m_last(last), m_depth(depth) {
        if (m_depth > 0 && first <= last) m_thread = std::thread([this] { run(); });
    }
    ReadAhead(const ReadAhead&) = delete;
    ReadAhead& operator=(const ReadAhead&) = delete;
    ~ReadAhead() {
        {
            std::lock_guard lock(m_mutex);
            m_stop = true;
        }
        m_changed.notify_all();
        if (m_thread.joinable()) m_thread.join();
    }

    /// The next item in order; rethrows what producing it threw. Call at most last - first + 1
    /// times.
    T next() {
        if (m_depth == 0) return m_produce(m_next_to_make++);
        std::unique_lock lock(m_mutex);
        m_changed.wait(lock, [&] { return !m_ready.empty(); });
        Slot slot = std::move(m_ready.front());
        m_ready.pop_front();
        lock.unlock();
        m_changed.notify_all();
        if (slot.error) std::rethrow_exception(slot.error);
        return std::move(slot.item);
    }

private:
    struct Slot {
        T item{};
        std::exception_ptr error;
    };

    void run() {
        for (int i = m_next_to_make; i <= m_last; ++i) {
            {
                std::unique_lock lock(m_mutex);
                m_changed.wait(lock, [&] { return m_stop || m_ready.size() < m_depth; });
                if (m_stop) return;
            }
            Slot slot;
            try {
                slot.item = m_produce(i);
            } catch (...) {
                slot.error = std::current_exception();
            }
            const bool failed = slot.error != nullptr;
            {
                std::lock_guard lock(m_mutex);
                m_ready.push_back(std::move(slot));
            }
            m_changed.notify_all();
            if (failed) return;
        }
    }

    std::function<T(int)> m_produce;
    int m_next_to_make;  // the producer thread's first index, or next()'s own counter (depth 0)
    int m_last;
    size_t m_depth;
    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::deque<Slot> m_ready;
    bool m_stop = false;
    std::thread m_thread;
};

/// Items a consumer is done with, kept for a producer (on another thread, say a ReadAhead's)
/// to refill: their memory is reused, their values never read. At most `capacity` are kept;
/// take() gives a new T when none is.
template <typename T>
class Recycler {
public:
    explicit Recycler(size_t capacity) : m_capacity(capacity) {}

    void give(T item) {
        std::lock_guard lock(m_mutex);
        if (m_items.size() < m_capacity) m_items.push_back(std::move(item));
    }
    T take() {
        std::lock_guard lock(m_mutex);
        if (m_items.empty()) return T{};
        T item = std::move(m_items.back());
        m_items.pop_back();
        return item;
    }

private:
    size_t m_capacity;
    std::mutex m_mutex;
    std::deque<T> m_items;
};

}  // namespace mstamp::core
