// Consistency of a glTF asset: hierarchy order, cross references, keyframe tables.
#include "core/io/gltf_asset.h"

#include <cmath>

#include "core/error.h"

namespace mstamp::core {

namespace {

std::string object(const char* kind, size_t index, const std::string& name) {
    std::string s = std::string(kind) + " " + std::to_string(index);
    if (!name.empty()) s += " '" + name + "'";
    return s;
}

const char* path_name(GltfPath p) {
    switch (p) {
        case GltfPath::Translation:
            return "translation";
        case GltfPath::Rotation:
            return "rotation";
        case GltfPath::Scale:
            return "scale";
        case GltfPath::Weights:
            return "weights";
    }
    return "?";
}

}  // namespace

int GltfAsset::animation_index(const std::string& name) const {
    for (size_t i = 0; i < animations.size(); ++i)
        if (animations[i].name == name) return int(i);
    throw Error(path, "animation '" + name + "' not found; clips: " +
                          (animations.empty() ? std::string("(none)") : clip_list()));
}

std::string GltfAsset::clip_list() const {
    std::string s;
    for (size_t i = 0; i < animations.size(); ++i) s += (i ? ", " : "") + animations[i].name;
    return s;
}

void finalize_hierarchy(GltfAsset& asset) {
    const int n = int(asset.nodes.size());
    for (GltfNode& node : asset.nodes) node.parent = -1;
    for (int i = 0; i < n; ++i)
        for (int c : asset.nodes[i].children) {
            if (c < 0 || c >= n)
                throw Error(asset.path, object("node", i, asset.nodes[i].name) + ": child " +
                                            std::to_string(c) + " is out of range (" +
                                            std::to_string(n) + " nodes)");
            if (asset.nodes[c].parent >= 0 || c == i)
                throw Error(asset.path, object("node", c, asset.nodes[c].name) +
                                            " has more than one parent or is its own child");
            asset.nodes[c].parent = i;
        }
    if (asset.roots.empty())
        for (int i = 0; i < n; ++i)
            if (asset.nodes[i].parent < 0) asset.roots.push_back(i);
    for (int r : asset.roots) {
        if (r < 0 || r >= n)
            throw Error(asset.path, "scene root " + std::to_string(r) + " is out of range");
        if (asset.nodes[r].parent >= 0)
            throw Error(asset.path, object("node", r, asset.nodes[r].name) +
                                        " is a scene root but also a child");
    }
    // Breadth-first from the scene roots, then from the other parentless nodes (joints may
    // live outside the scene): parents come before their children. Every node has at most one
    // parent and roots have none, so a cycle is never reached from a root; it is left out.
    asset.order.clear();
    std::vector<char> seen(n, 0);
    auto visit_from = [&](const std::vector<int>& starts) {
        const size_t begin = asset.order.size();
        for (int r : starts)
            if (!seen[r]) {
                seen[r] = 1;
                asset.order.push_back(r);
            }
        for (size_t k = begin; k < asset.order.size(); ++k)
            for (int c : asset.nodes[asset.order[k]].children)
                if (!seen[c]) {
                    seen[c] = 1;
                    asset.order.push_back(c);
                }
    };
    visit_from(asset.roots);
    asset.scene_node_count = asset.order.size();
    std::vector<int> others;
    for (int i = 0; i < n; ++i)
        if (asset.nodes[i].parent < 0) others.push_back(i);
    visit_from(others);
}

void validate(const GltfAsset& a) {
    const std::string& f = a.path;
    const size_t nodes = a.nodes.size();
    for (size_t i = 0; i < nodes; ++i) {
        const GltfNode& node = a.nodes[i];
        const std::string what = object("node", i, node.name);
        if (node.mesh < -1 || node.mesh >= int(a.meshes.size()))
            throw Error(f, what + ": mesh " + std::to_string(node.mesh) + " is out of range");
        if (node.skin < -1 || node.skin >= int(a.skins.size()))
            throw Error(f, what + ": skin " + std::to_string(node.skin) + " is out of range");
        if (node.skin >= 0 && node.mesh < 0) throw Error(f, what + " has a skin but no mesh");
        if (!node.weights.empty() && node.mesh >= 0 &&
            node.weights.size() != a.meshes[node.mesh].target_count())
            throw Error(f, what + ": " + std::to_string(node.weights.size()) +
                               " morph weights for " +
                               std::to_string(a.meshes[node.mesh].target_count()) + " targets");
    }
    for (size_t m = 0; m < a.meshes.size(); ++m) {
        const GltfMesh& mesh = a.meshes[m];
        const size_t targets = mesh.target_count();
        if (!mesh.weights.empty() && mesh.weights.size() != targets)
            throw Error(f, object("mesh", m, mesh.name) + ": " +
                               std::to_string(mesh.weights.size()) + " default weights for " +
                               std::to_string(targets) + " targets");
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const GltfPrimitive& prim = mesh.primitives[p];
            const std::string what =
                object("mesh", m, mesh.name) + " primitive " + std::to_string(p);
            const size_t n = prim.positions.size();
            auto check_len = [&](size_t len, const char* channel) {
                if (len != 0 && len != n)
                    throw Error(f, what + ": " + channel + " has " + std::to_string(len) +
                                       " entries for " + std::to_string(n) + " vertices");
            };
            check_len(prim.normals.size(), "NORMAL");
            check_len(prim.tangents.size(), "TANGENT");
            check_len(prim.uvs.size(), "TEXCOORD_0");
            check_len(prim.colors.size(), "COLOR_0");
            check_len(prim.joints.size(), "JOINTS_0");
            check_len(prim.weights.size(), "WEIGHTS_0");
            if (prim.joints.size() != prim.weights.size())
                throw Error(f, what + ": JOINTS_0 and WEIGHTS_0 must come together");
            if (prim.targets.size() != targets)
                throw Error(f, what + ": " + std::to_string(prim.targets.size()) +
                                   " morph targets, the mesh's first primitive has " +
                                   std::to_string(targets));
            for (const GltfMorphTarget& t : prim.targets) {
                check_len(t.positions.size(), "morph target POSITION");
                check_len(t.normals.size(), "morph target NORMAL");
                check_len(t.tangents.size(), "morph target TANGENT");
            }
            for (const glm::uvec3& t : prim.triangles)
                if (t.x >= n || t.y >= n || t.z >= n)
                    throw Error(f, what + ": triangle index out of range (" + std::to_string(n) +
                                       " vertices)");
            if (prim.material < -1 || prim.material >= int(a.materials.size()))
                throw Error(
                    f, what + ": material " + std::to_string(prim.material) + " is out of range");
            for (const glm::vec3& v : prim.positions)
                if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                    throw Error(f, what + ": POSITION holds NaN or Inf");
        }
    }
    // Skinned meshes: every joint index must name a joint of the skin the node uses.
    for (size_t i = 0; i < nodes; ++i) {
        const GltfNode& node = a.nodes[i];
        if (node.skin < 0) continue;
        const size_t joints = a.skins[node.skin].joints.size();
        for (const GltfPrimitive& prim : a.meshes[node.mesh].primitives) {
            if (prim.joints.empty())
                throw Error(f, object("node", i, node.name) + ": skinned mesh " +
                                   std::to_string(node.mesh) + " has no JOINTS_0/WEIGHTS_0");
            for (const glm::u16vec4& j : prim.joints)
                for (int k = 0; k < 4; ++k)
                    if (j[k] >= joints)
                        throw Error(f, "mesh " + std::to_string(node.mesh) + ": JOINTS_0 index " +
                                           std::to_string(j[k]) + " exceeds skin " +
                                           std::to_string(node.skin) + "'s " +
                                           std::to_string(joints) + " joints");
        }
    }
    for (size_t s = 0; s < a.skins.size(); ++s) {
        const GltfSkin& skin = a.skins[s];
        const std::string what = object("skin", s, skin.name);
        if (skin.joints.empty()) throw Error(f, what + " has no joints");
        if (skin.joints.size() > kGltfMaxJoints)
            throw Error(f, what + " has " + std::to_string(skin.joints.size()) +
                               " joints, more than the " + std::to_string(kGltfMaxJoints) +
                               " allowed");
        if (skin.inverse_bind_matrices.size() != skin.joints.size())
            throw Error(f, what + ": " + std::to_string(skin.inverse_bind_matrices.size()) +
                               " inverse bind matrices for " + std::to_string(skin.joints.size()) +
                               " joints");
        for (int j : skin.joints)
            if (j < 0 || j >= int(nodes))
                throw Error(f, what + ": joint node " + std::to_string(j) + " is out of range");
    }
    for (size_t ai = 0; ai < a.animations.size(); ++ai) {
        const GltfAnimation& anim = a.animations[ai];
        const std::string what = object("animation", ai, anim.name);
        for (size_t si = 0; si < anim.samplers.size(); ++si) {
            const GltfSampler& s = anim.samplers[si];
            const std::string sw = what + " sampler " + std::to_string(si);
            if (s.times.empty()) throw Error(f, sw + " has no keyframes");
            for (size_t k = 0; k < s.times.size(); ++k) {
                if (!std::isfinite(s.times[k]) || s.times[k] < 0.0f)
                    throw Error(f, sw + ": keyframe time " + std::to_string(k) +
                                       " is negative or not finite");
                if (k > 0 && !(s.times[k] > s.times[k - 1]))
                    throw Error(f, sw + ": keyframe times must strictly increase (key " +
                                       std::to_string(k) + ")");
            }
            const size_t per_key =
                size_t(s.components) * (s.interpolation == GltfInterpolation::CubicSpline ? 3 : 1);
            if (s.components <= 0 || s.values.size() != per_key * s.times.size())
                throw Error(f, sw + ": " + std::to_string(s.values.size()) + " output values for " +
                                   std::to_string(s.times.size()) + " keyframes");
        }
        for (size_t ci = 0; ci < anim.channels.size(); ++ci) {
            const GltfChannel& c = anim.channels[ci];
            const std::string cw = what + " channel " + std::to_string(ci);
            if (c.sampler < 0 || c.sampler >= int(anim.samplers.size()))
                throw Error(f, cw + ": sampler " + std::to_string(c.sampler) + " is out of range");
            if (c.node < 0 || c.node >= int(nodes))
                throw Error(f, cw + ": node " + std::to_string(c.node) + " is out of range");
            const GltfNode& node = a.nodes[c.node];
            if (node.has_matrix && c.path != GltfPath::Weights)
                throw Error(f, cw + " animates node " + std::to_string(c.node) +
                                   ", which has a matrix (glTF allows TRS nodes only)");
            int expected = c.path == GltfPath::Rotation ? 4 : 3;
            if (c.path == GltfPath::Weights) {
                if (node.mesh < 0)
                    throw Error(f, cw + " animates weights of node " + std::to_string(c.node) +
                                       ", which has no mesh");
                expected = int(a.meshes[node.mesh].target_count());
            }
            if (anim.samplers[c.sampler].components != expected)
                throw Error(f, cw + " (" + path_name(c.path) + ") has " +
                                   std::to_string(anim.samplers[c.sampler].components) +
                                   " components per key, expected " + std::to_string(expected));
        }
    }
    for (size_t m = 0; m < a.materials.size(); ++m) {
        const GltfMaterial& mat = a.materials[m];
        for (const GltfTextureRef* t : {&mat.base_color_texture, &mat.metallic_roughness_texture,
                                        &mat.normal_texture, &mat.emissive_texture})
            if (t->image < -1 || t->image >= int(a.images.size()))
                throw Error(f, object("material", m, mat.name) + ": texture image " +
                                   std::to_string(t->image) + " is out of range");
    }
    for (size_t i = 0; i < a.images.size(); ++i) {
        const GltfImage& im = a.images[i];
        if (im.rgba.size() != size_t(im.width) * size_t(im.height) * 4)
            throw Error(f, object("image", i, im.name) + ": pixel data does not match " +
                               std::to_string(im.width) + "x" + std::to_string(im.height));
    }
}

}  // namespace mstamp::core
