// File patterns naming one file per frame: "water.####.ply" or "water.%04d.ply".
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mstamp::core {

/// A per-frame file name pattern. `#` runs give the zero-padded width (`####` → 0042);
/// printf-style `%d` / `%04d` work too. A path without either names a single file.
class FramePattern {
public:
    /// Throws mstamp::Error when the pattern holds more than one frame field.
    explicit FramePattern(std::string pattern);

    const std::string& pattern() const { return m_pattern; }
    bool is_sequence() const { return m_has_field; }
    /// The path of one frame (the pattern itself when it is not a sequence).
    std::string path(int frame) const;
    /// The frame number a path names, if it matches the pattern.
    std::optional<int> match(const std::string& path) const;
    /// Frame numbers of the files present on disk, ascending.
    std::vector<int> frames_on_disk() const;

private:
    std::string m_pattern;
    std::string m_prefix;
    std::string m_suffix;
    int m_width = 0;
    bool m_has_field = false;
};

}  // namespace mstamp::core
