// A progress bar on a terminal that stays silent when the output is a log.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace mstamp::core {

/// Draws "label [#####.....] 42/100 ETA 3s" on stderr when it is a terminal; prints nothing
/// otherwise (summaries are the caller's). Thread safe: `advance` may be called from workers.
class Progress {
public:
    Progress(std::string label, int64_t total);
    ~Progress();
    void advance(int64_t n = 1);
    /// Clears the bar line.
    void finish();
    /// Seconds since construction.
    double elapsed_seconds() const;
    static bool is_terminal();

private:
    void draw(int64_t done);

    std::string m_label;
    int64_t m_total;
    std::atomic<int64_t> m_done{0};
    bool m_enabled;
    bool m_finished = false;
    std::chrono::steady_clock::time_point m_start;
    std::chrono::steady_clock::time_point m_last_draw;
    std::mutex m_mutex;
};

}  // namespace mstamp::core
