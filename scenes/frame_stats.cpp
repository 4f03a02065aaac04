// Per-frame render figures: written beside each frame, read back by `mstamp report --html`.
#include "scenes/frame_stats.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace mstamp::scenes {

namespace {

constexpr const char* kFormat = "mstamp.frame_stats/1";

}  // namespace

std::string frame_stats_path(const std::string& frame_path) {
    std::filesystem::path p(frame_path);
    p.replace_extension(".render.json");
    return p.string();
}

void write_frame_stats(const FrameReport& r) {
    nlohmann::ordered_json j;
    j["format"] = kFormat;
    j["frame"] = r.frame;
    j["stamps"] = r.stamps;
    j["hidden"] = r.hidden;
    j["poses"] = {{"built", r.prototypes.built},
                  {"reused", r.prototypes.reused},
                  {"evicted", r.prototypes.evicted}};
    j["seconds"] = {{"assembly", r.assembly_seconds},
                    {"base", r.surfacing_seconds},
                    {"render", r.render_seconds}};
    const std::string text = j.dump() + "\n";
    core::write_file_atomically(frame_stats_path(r.path), [&](std::ostream& os) { os << text; });
}

std::optional<FrameReport> read_frame_stats(const std::string& frame_path) {
    const std::string path = frame_stats_path(frame_path);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(core::read_file(path));
    } catch (const nlohmann::json::exception& e) {
        throw Error(path, std::string("invalid JSON: ") + e.what());
    }
    auto fail = [&](const std::string& pointer, const std::string& message) -> Error {
        return Error(path + ":" + pointer, message);
    };
    if (!j.is_object() || j.value("format", "") != kFormat)
        throw fail("/format", std::string("expected \"") + kFormat + "\"");
    auto count = [&](const nlohmann::json& parent, const char* key, const std::string& pointer) {
        if (!parent.is_object() || !parent.contains(key) || !parent[key].is_number_unsigned())
            throw fail(pointer + "/" + key, "expected a count >= 0");
        return parent[key].get<size_t>();
    };
    auto seconds = [&](const nlohmann::json& parent, const char* key) {
        if (!parent.is_object() || !parent.contains(key) || !parent[key].is_number() ||
            !std::isfinite(parent[key].get<double>()) || parent[key].get<double>() < 0)
            throw fail(std::string("/seconds/") + key, "expected seconds >= 0");
        return parent[key].get<double>();
    };
    FrameReport r;
    r.path = frame_path;
    if (!j.contains("frame") || !j["frame"].is_number_integer())
        throw fail("/frame", "expected a frame number");
    r.frame = j["frame"].get<int>();
    r.stamps = count(j, "stamps", "");
    r.hidden = count(j, "hidden", "");
    const nlohmann::json poses = j.value("poses", nlohmann::json());
    r.prototypes.built = count(poses, "built", "/poses");
    r.prototypes.reused = count(poses, "reused", "/poses");
    r.prototypes.evicted = count(poses, "evicted", "/poses");
    const nlohmann::json s = j.value("seconds", nlohmann::json());
    r.assembly_seconds = seconds(s, "assembly");
    r.surfacing_seconds = seconds(s, "base");
    r.render_seconds = seconds(s, "render");
    return r;
}

}  // namespace mstamp::scenes
