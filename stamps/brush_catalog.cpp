// Brush lookup for shaders: the in-memory catalog and clip lengths in frames.
#include "stamps/brush_catalog.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "core/error.h"

namespace mstamp::stamps {

const ClipInfo* BrushInfo::clip(std::string_view clip_name) const {
    for (const ClipInfo& c : clips)
        if (c.name == clip_name) return &c;
    return nullptr;
}

void InMemoryBrushCatalog::add(BrushInfo brush) {
    const std::string where = "brush '" + brush.name + "'";
    if (brush.name.empty()) throw Error("brush catalog", "a brush needs a name");
    if (!(brush.radius > 0.0) || !std::isfinite(brush.radius))
        throw Error(where, "radius must be > 0, got " + std::to_string(brush.radius));
    if (glm::length(brush.forward) == 0.0f || glm::length(brush.up) == 0.0f)
        throw Error(where, "forward and up axes must be non-zero");
    if (glm::length(glm::cross(glm::normalize(brush.forward), glm::normalize(brush.up))) < 1e-4f)
        throw Error(where, "forward and up axes must not be parallel");
    for (const ClipInfo& c : brush.clips)
        if (!(c.duration_seconds >= 0.0) || !std::isfinite(c.duration_seconds))
            throw Error(where, "clip '" + c.name + "' has a negative or non-finite duration");
    std::string name = brush.name;
    m_brushes[name] = std::move(brush);
}

const BrushInfo* InMemoryBrushCatalog::find(std::string_view name) const {
    auto it = m_brushes.find(name);
    return it == m_brushes.end() ? nullptr : &it->second;
}

std::vector<std::string> InMemoryBrushCatalog::names() const {
    std::vector<std::string> out;
    for (const auto& [name, b] : m_brushes) out.push_back(name);
    return out;
}

int clip_frame_count(const ClipInfo& clip, double fps) {
    if (clip.duration_seconds <= 0.0) return 0;
    // Tolerate rounding in durations that are whole frames (1.0 s at 24 fps is 24 frames).
    return std::max(1, int(std::ceil(clip.duration_seconds * fps - 1e-6)));
}

BrushInfo brush_info(const Brush& brush, const std::string& name) {
    BrushInfo info;
    info.name = name;
    info.radius = double(brush.frame().radius);
    info.forward = brush.frame().forward;
    info.up = brush.frame().up;
    info.clips = brush.clips();
    info.param_names.emplace();
    for (const ParamInfo& p : brush.params()) info.param_names->push_back(p.name);
    info.morph_targets = brush.morph_targets();
    return info;
}

}  // namespace mstamp::stamps
