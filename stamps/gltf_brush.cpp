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

std::vector<std::string> GltfBrush::morph_targets() const {
    std::vector<std::string> names;
    for (const core::GltfMesh& mesh : asset().meshes) {
        if (mesh.target_count() > names.size()) names.resize(mesh.target_count());
        for (size_t k = 0; k < mesh.target_names.size() && k < names.size(); ++k)
            if (names[k].empty()) names[k] = mesh.target_names[k];
    }
    return names;
}

core::Mesh GltfBrush::pose_shape(const PoseKey& key) const {
    const int clips = int(asset().animations.size());
    if (key.clip >= clips || key.blend_clip >= clips)
        throw Error(name(), "clip " + std::to_string(std::max(key.clip, key.blend_clip)) + " is out of range");
    const double t = key.clip < 0 ? 0.0 : std::min(key_time(key), clip_duration(key.clip));
    const bool has_morph = key.morph_target[0] >= 0;
    if (key.blend_clip < 0 && !has_morph) return m_poser.pose(key.clip, t);
    core::GltfNodePose np = m_poser.node_pose(key.clip, t);
    if (key.blend_clip >= 0) {
        const double bt = std::min(double(key.blend_time_step) / pose_rate(), clip_duration(key.blend_clip));
        np = m_poser.blend(m_poser.node_pose(key.blend_clip, bt), np, float(key_blend_weight(key)));
    }
    // Morph weights by target index, on every mesh that has that target.
    for (size_t m = 0; m < key.morph_target.size() && key.morph_target[m] >= 0; ++m)
        for (std::vector<float>& w : np.weights)
            if (size_t(key.morph_target[m]) < w.size()) w[size_t(key.morph_target[m])] = float(key_morph_weight(key, m));
    return m_poser.pose(np);
}

}  // namespace mstamp::stamps
