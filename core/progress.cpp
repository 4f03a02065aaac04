// Terminal progress bar.
#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace mstamp::core {

bool Progress::is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, int64_t total)
    : m_label(std::move(label)), m_total(total), m_enabled(is_terminal()),
      m_start(std::chrono::steady_clock::now()), m_last_draw(m_start) {}

Progress::~Progress() { finish(); }

double Progress::elapsed_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
}

void Progress::advance(int64_t n) {
    const int64_t done = m_done.fetch_add(n) + n;
    if (!m_enabled) return;
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard lock(m_mutex);
    if (done < m_total && now - m_last_draw < std::chrono::milliseconds(100)) return;
    m_last_draw = now;
    draw(done);
}

void Progress::draw(int64_t done) {
    const int width = 30;
    const double frac = m_total > 0 ? double(done) / double(m_total) : 1.0;
    const int filled = int(frac * width);
    std::string bar(size_t(filled), '#');
    bar.append(size_t(width - filled), '.');
    const double elapsed = elapsed_seconds();
    const double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
    std::fprintf(stderr, "\r%s [%s] %lld/%lld  %.1fs, %.0fs left ", m_label.c_str(), bar.c_str(),
                 static_cast<long long>(done), static_cast<long long>(m_total), elapsed, eta);
    std::fflush(stderr);
}

void Progress::finish() {
    if (m_finished) return;
    m_finished = true;
    if (!m_enabled) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
}

}  // namespace mstamp::core
