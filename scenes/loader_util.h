// Helpers the scene file loaders share (internal to scenes/; brings in nlohmann/json).
#pragma once

#include <filesystem>
#include <string>

#include "core/io/json_reader.h"

namespace mstamp::scenes {

/// `path` resolved against the scene's folder `dir` (absolute paths stay as they are).
inline std::string resolve_path(const std::string& dir, const std::string& path) {
    if (path.empty()) return path;
    const std::filesystem::path p(path);
    if (p.is_absolute()) return p.lexically_normal().string();
    return (std::filesystem::path(dir) / p).lexically_normal().string();
}

/// Records "no such file: PATH" at child `key` of `node` when `path` does not exist.
inline void check_exists(core::JsonNode& node, const std::string& key, const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) node.error_at(key, "no such file: " + path);
}

}  // namespace mstamp::scenes
