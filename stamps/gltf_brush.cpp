// glTF brushes: clips from the asset's animations, frame from its rest pose and scene extras.
#include "stamps/gltf_brush.h"

#include <filesystem>
#include <glm/geometric.hpp>

#include "core/error.h"

namespace mstamp::stamps {

GltfBrush::GltfBrush(const std::string& path)
    : GltfBrush(std::make_shared<const core::GltfAsset>(core::load_gltf(path)),
                std::filesystem::path(path).filename().string()) {}

GltfBrush::GltfBrush(std::shared_ptr<const core::GltfAsset> asset, const std::string& name)
    : Brush(name), m_poser(std::move(asset)) {
    const core::GltfAsset& a = m_poser.asset();
    auto unit = [&](const glm::vec3& v, const char* what) {
        const float len = glm::length(v);
        if (!(len > 0.0f))
            throw Error(a.path, std::string("scene extras: ") + what + " must not be zero");
        return v / len;
    };
    if (a.forward) m_frame.forward = unit(*a.forward, "forward");
    if (a.up) m_frame.up = unit(*a.up, "up");
    if (std::abs(glm::dot(m_frame.forward, m_frame.up)) > 1e-3f)
        throw Error(a.path, "scene extras: forward and up must be orthogonal");
    if (a.pivot) m_frame.pivot = *a.pivot;
    fit_frame(m_poser.rest());  // after the axes: the deformers' extent is along forward
}

std::vector<ClipInfo> GltfBrush::clips() const {
    std::vector<ClipInfo> out;
    for (const core::GltfAnimation& anim : asset().animations)
        out.push_back({anim.name, anim.duration});
    return out;
}

double GltfBrush::clip_duration(int clip) const {
    const auto& anims = asset().animations;
    return clip >= 0 && clip < int(anims.size()) ? double(anims[clip].duration) : 0.0;
}

core::Mesh GltfBrush::pose_shape(const PoseKey& key) const {
    if (key.clip >= int(asset().animations.size()))
        throw Error(name(), "clip " + std::to_string(key.clip) + " is out of range");
    return m_poser.pose(key.clip,
                        key.clip < 0 ? 0.0 : std::min(key_time(key), clip_duration(key.clip)));
}

}  // namespace mstamp::stamps
