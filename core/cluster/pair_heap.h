// An addressable min-heap of cluster pairs, one entry per cluster (agglomeration's queue).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mstamp::core {

/// A min-heap of cluster pairs holding at most one entry per slot (its best partner),
/// addressable by slot so that an entry is replaced in place instead of piling up stale ones.
/// Four children per node: half the levels of a binary heap, and a node's children share a
/// cache line, so that the frequent sift-downs (a partner's key only grows) touch less memory.
/// Entries are totally ordered by (key, a, b), so the top does not depend on the layout.
class PairHeap {
  public:
    struct Node {
        double key;
        uint32_t a, b;
        bool operator<(const Node& o) const {
            if (key != o.key) return key < o.key;
            if (a != o.a) return a < o.a;
            return b < o.b;
        }
    };

    explicit PairHeap(size_t slots) : m_pos(slots, -1) {}
    bool empty() const { return m_heap.empty(); }
    const Node& top() const { return m_heap.front(); }

    void set(uint32_t a, double key, uint32_t b) {
        const Node n{key, a, b};
        if (m_pos[a] < 0) {
            m_heap.push_back(n);
            m_pos[a] = int32_t(m_heap.size() - 1);
            sift_up(m_heap.size() - 1);
            return;
        }
        const size_t i = size_t(m_pos[a]);
        const bool up = n < m_heap[i];
        m_heap[i] = n;
        if (up)
            sift_up(i);
        else
            sift_down(i);
    }

    /// Hands the entry of slot `from` (which must hold one) to slot `to` (which must not),
    /// with a new key and partner: a merge replaces the top by the merged cluster in one sift.
    void replace(uint32_t from, uint32_t to, double key, uint32_t b) {
        const size_t i = size_t(m_pos[from]);
        m_pos[from] = -1;
        const Node n{key, to, b};
        const bool up = n < m_heap[i];
        m_heap[i] = n;
        m_pos[to] = int32_t(i);
        if (up)
            sift_up(i);
        else
            sift_down(i);
    }

    void remove(uint32_t a) {
        if (m_pos[a] < 0) return;
        const size_t i = size_t(m_pos[a]);
        m_pos[a] = -1;
        const Node last = m_heap.back();
        m_heap.pop_back();
        if (i == m_heap.size()) return;
        m_heap[i] = last;
        m_pos[last.a] = int32_t(i);
        if (i > 0 && last < m_heap[(i - 1) / kArity])
            sift_up(i);
        else
            sift_down(i);
    }

  private:
    static constexpr size_t kArity = 4;

    void sift_up(size_t i) {
        const Node n = m_heap[i];
        while (i > 0) {
            const size_t parent = (i - 1) / kArity;
            if (!(n < m_heap[parent])) break;
            m_heap[i] = m_heap[parent];
            m_pos[m_heap[i].a] = int32_t(i);
            i = parent;
        }
        m_heap[i] = n;
        m_pos[n.a] = int32_t(i);
    }
    void sift_down(size_t i) {
        const Node n = m_heap[i];
        const size_t size = m_heap.size();
        for (;;) {
            const size_t first = kArity * i + 1;
            if (first >= size) break;
            const size_t last = std::min(first + kArity, size);
            size_t child = first;
            for (size_t c = first + 1; c < last; ++c)
                if (m_heap[c] < m_heap[child]) child = c;
            if (!(m_heap[child] < n)) break;
            m_heap[i] = m_heap[child];
            m_pos[m_heap[i].a] = int32_t(i);
            i = child;
        }
        m_heap[i] = n;
        m_pos[n.a] = int32_t(i);
    }

    std::vector<Node> m_heap;
    std::vector<int32_t> m_pos;
};

}  // namespace mstamp::core
