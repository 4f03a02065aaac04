// Frame pattern parsing, formatting, matching and directory scans.
#include "core/io/frame_pattern.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "core/error.h"

namespace mstamp::core {

namespace fs = std::filesystem;

FramePattern::FramePattern(std::string pattern) : m_pattern(std::move(pattern)) {
    static const std::regex printf_field(R"(%(0?)(\d*)d)");
    const std::string file = fs::path(m_pattern).filename().string();
    const size_t dir_len = m_pattern.size() - file.size();
    int fields = 0;
    std::smatch m;
    if (std::regex_search(file, m, printf_field)) {
        ++fields;
        m_prefix = m_pattern.substr(0, dir_len) + m.prefix().str();
        m_suffix = m.suffix().str();
        m_width = m[2].length() ? std::stoi(m[2].str()) : 0;
        if (m_suffix.find("%") != std::string::npos) ++fields;
    }
    const size_t hash = file.find('#');
    if (hash != std::string::npos) {
        ++fields;
        size_t end = hash;
        while (end < file.size() && file[end] == '#') ++end;
        m_prefix = m_pattern.substr(0, dir_len) + file.substr(0, hash);
        m_suffix = file.substr(end);
        m_width = int(end - hash);
        if (m_suffix.find('#') != std::string::npos) ++fields;
    }
    if (fields > 1) throw Error(m_pattern, "pattern has more than one frame-number field");
    m_has_field = fields == 1;
}

std::string FramePattern::path(int frame) const {
    if (!m_has_field) return m_pattern;
    const int width = std::clamp(m_width, 0, 16);
    char buf[40];
    if (frame < 0) std::snprintf(buf, sizeof buf, "-%0*d", std::max(width - 1, 0), -frame);
    else std::snprintf(buf, sizeof buf, "%0*d", width, frame);
    return m_prefix + buf + m_suffix;
}

std::optional<int> FramePattern::match(const std::string& file) const {
    if (!m_has_field) return std::nullopt;
    const std::string name = fs::path(file).filename().string();
    const std::string prefix = fs::path(m_prefix + "0").filename().string();
    const std::string pre = prefix.substr(0, prefix.size() - 1);
    if (name.size() <= pre.size() + m_suffix.size()) return std::nullopt;
    if (name.compare(0, pre.size(), pre) != 0) return std::nullopt;
    if (name.compare(name.size() - m_suffix.size(), m_suffix.size(), m_suffix) != 0) return std::nullopt;
    const std::string digits = name.substr(pre.size(), name.size() - pre.size() - m_suffix.size());
    size_t start = digits[0] == '-' ? 1 : 0;
    if (start == digits.size()) return std::nullopt;
    for (size_t i = start; i < digits.size(); ++i)
        if (digits[i] < '0' || digits[i] > '9') return std::nullopt;
    if (digits.size() > 9) return std::nullopt;
    const int frame = std::stoi(digits);
    // "####" must be zero-padded to its width; a longer number is fine past the width.
    if (fs::path(path(frame)).filename().string() != name) return std::nullopt;
    return frame;
}

std::vector<int> FramePattern::frames_on_disk() const {
    std::vector<int> frames;
    if (!m_has_field) return frames;
    fs::path dir = fs::path(m_prefix + "0").parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return frames;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
        if (!entry.is_regular_file(ec)) continue;
        if (auto f = match(entry.path().string())) frames.push_back(*f);
    }
    std::sort(frames.begin(), frames.end());
    return frames;
}

}  // namespace mstamp::core
