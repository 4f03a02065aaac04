// glTF 2.0 animation evaluation: samplers, node hierarchy, morph targets, skinning.
#include "core/io/gltf_pose.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"

namespace mstamp::core {

double clip_time(double t, double duration, const Playback& playback) {
    if (!(duration > 0.0)) return 0.0;
    switch (playback.mode) {
        case PlayMode::Loop: {
            double u = std::fmod(t, duration);
            return u < 0.0 ? u + duration : u;
        }
        case PlayMode::Once:
            return std::clamp(t, 0.0, duration);
        case PlayMode::PingPong: {
            double u = std::fmod(t, 2.0 * duration);
            if (u < 0.0) u += 2.0 * duration;
            return u > duration ? 2.0 * duration - u : u;
        }
        case PlayMode::Hold:
            return std::clamp(playback.hold_time, 0.0, duration);
    }
    return 0.0;
}

namespace {

void normalize4(float* q) {
    const float len2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (len2 > 0.0f) {
        const float inv = 1.0f / std::sqrt(len2);
        for (int c = 0; c < 4; ++c) q[c] *= inv;
    }
}

/// Spherical interpolation along the shorter arc (x,y,z,w order), then normalised.
void slerp(const float* a_in, const float* b_in, float s, float* out) {
    // Keys are unit quaternions by the specification; exporters round them, so normalise first.
    float a[4], b[4];
    std::copy_n(a_in, 4, a);
    std::copy_n(b_in, 4, b);
    normalize4(a);
    normalize4(b);
    float d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    float sign = 1.0f;
    if (d < 0.0f) {
        d = -d;
        sign = -1.0f;
    }
    float wa, wb;
    if (d > 0.9995f) {
        // Nearly parallel: linear interpolation is exact to float precision and avoids 0/0.
        wa = 1.0f - s;
        wb = s;
    } else {
        const float theta = std::acos(d);
        const float inv = 1.0f / std::sin(theta);
        wa = std::sin((1.0f - s) * theta) * inv;
        wb = std::sin(s * theta) * inv;
    }
    float len2 = 0.0f;
    for (int c = 0; c < 4; ++c) {
        out[c] = wa * a[c] + sign * wb * b[c];
        len2 += out[c] * out[c];
    }
    const float inv_len = len2 > 0.0f ? 1.0f / std::sqrt(len2) : 0.0f;
    for (int c = 0; c < 4; ++c) out[c] *= inv_len;
}

/// A matrix's normal transform up to a positive scale: the cofactor matrix, sign-corrected.
glm::mat3 normal_matrix(const glm::mat3& m) {
    glm::mat3 cof(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
    return glm::dot(m[0], cof[0]) < 0.0f ? -cof : cof;
}

glm::vec3 safe_normalize(const glm::vec3& v) {
    const float len = glm::length(v);
    return len > 0.0f ? v / len : glm::vec3(0.0f, 1.0f, 0.0f);
}

}  // namespace

void sample(const GltfSampler& s, float t, bool is_rotation, float* out) {
    const int nc = s.components;
    const size_t keys = s.times.size();
    const bool cubic = s.interpolation == GltfInterpolation::CubicSpline;
    // Stride between keys and the offset of the value inside a key (cubic keys: in, value, out).
    const size_t stride = size_t(nc) * (cubic ? 3 : 1);
    const size_t value = cubic ? size_t(nc) : 0;
    auto copy_key = [&](size_t k) {
        std::copy_n(s.values.begin() + k * stride + value, nc, out);
        if (is_rotation) normalize4(out);
    };
    if (keys == 1 || t <= s.times.front()) return copy_key(0);
    if (t >= s.times.back()) return copy_key(keys - 1);
    const size_t k =
        size_t(std::upper_bound(s.times.begin(), s.times.end(), t) - s.times.begin()) - 1;
    const float t0 = s.times[k], t1 = s.times[k + 1];
    const float dt = t1 - t0;
    const float u = (t - t0) / dt;
    const float* v0 = s.values.data() + k * stride + value;
    const float* v1 = s.values.data() + (k + 1) * stride + value;
    switch (s.interpolation) {
        case GltfInterpolation::Step:
            return copy_key(k);
        case GltfInterpolation::Linear:
            if (is_rotation) return slerp(v0, v1, u, out);
            for (int c = 0; c < nc; ++c) out[c] = v0[c] + u * (v1[c] - v0[c]);
            return;
        case GltfInterpolation::CubicSpline: {
            // glTF 2.0 Appendix C: p(u) = (2u³-3u²+1)v0 + (u³-2u²+u)·dt·b0 + (-2u³+3u²)v1 +
            // (u³-u²)·dt·a1, with b0 the out-tangent of key k and a1 the in-tangent of key k+1.
            const float* b0 = v0 + nc;
            const float* a1 = v1 - nc;
            const float u2 = u * u, u3 = u2 * u;
            const float h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
            const float h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
            for (int c = 0; c < nc; ++c)
                out[c] = h00 * v0[c] + h10 * dt * b0[c] + h01 * v1[c] + h11 * dt * a1[c];
            if (is_rotation) normalize4(out);
            return;
        }
    }
}

GltfPoser::GltfPoser(std::shared_ptr<const GltfAsset> asset) : m_asset(std::move(asset)) {
    MSTAMP_CHECK(m_asset);
    const GltfAsset& a = *m_asset;
    const bool any_uv = std::any_of(a.meshes.begin(), a.meshes.end(), [](const GltfMesh& m) {
        return std::any_of(m.primitives.begin(), m.primitives.end(),
                           [](const GltfPrimitive& q) { return !q.uvs.empty(); });
    });
    const bool any_color = std::any_of(a.meshes.begin(), a.meshes.end(), [](const GltfMesh& m) {
        return std::any_of(m.primitives.begin(), m.primitives.end(),
                           [](const GltfPrimitive& q) { return !q.colors.empty(); });
    });
    for (size_t k = 0; k < a.scene_node_count; ++k) {
        const int n = a.order[k];
        const GltfNode& node = a.nodes[n];
        if (node.mesh < 0) continue;
        m_items.push_back({n, uint32_t(m_vertex_count)});
        const GltfMesh& mesh = a.meshes[node.mesh];
        for (const GltfPrimitive& p : mesh.primitives) {
            const uint32_t base = uint32_t(m_vertex_count);
            if (!p.tangents.empty()) m_has_tangents = true;
            // Channels present on some primitives only are filled with neutral values elsewhere.
            if (any_uv) {
                if (p.uvs.empty())
                    m_static.uvs.resize(m_static.uvs.size() + p.positions.size(), glm::vec2(0.0f));
                else
                    m_static.uvs.insert(m_static.uvs.end(), p.uvs.begin(), p.uvs.end());
            }
            if (any_color) {
                if (p.colors.empty())
                    m_static.colors.resize(m_static.colors.size() + p.positions.size(),
                                           glm::vec4(1.0f));
                else
                    m_static.colors.insert(m_static.colors.end(), p.colors.begin(), p.colors.end());
            }
            MeshPart part;
            part.first_triangle = uint32_t(m_static.triangles.size());
            part.triangle_count = uint32_t(p.triangles.size());
            part.material = p.material;
            m_static.parts.push_back(part);
            for (const glm::uvec3& t : p.triangles)
                m_static.triangles.push_back(t + glm::uvec3(base));
            m_vertex_count += p.positions.size();
        }
    }
}

GltfNodePose GltfPoser::node_pose(int animation, double time_seconds) const {
    const GltfAsset& a = *m_asset;
    const size_t n = a.nodes.size();
    GltfNodePose p;
    p.translation.resize(n);
    p.rotation.resize(n);
    p.scale.resize(n);
    p.weights.resize(n);
    p.world.assign(n, glm::mat4(1.0f));
    for (size_t i = 0; i < n; ++i) {
        const GltfNode& node = a.nodes[i];
        p.translation[i] = node.translation;
        p.rotation[i] = node.rotation;
        p.scale[i] = node.scale;
        if (node.mesh >= 0)
            p.weights[i] = node.weights.empty() ? a.meshes[node.mesh].weights : node.weights;
    }
    if (animation >= 0) {
        MSTAMP_CHECK(animation < int(a.animations.size()));
        const GltfAnimation& anim = a.animations[animation];
        const float t = float(time_seconds);
        float buf[4];
        for (const GltfChannel& c : anim.channels) {
            const GltfSampler& s = anim.samplers[c.sampler];
            switch (c.path) {
                case GltfPath::Translation:
                    sample(s, t, false, buf);
                    p.translation[c.node] = {buf[0], buf[1], buf[2]};
                    break;
                case GltfPath::Rotation:
                    sample(s, t, true, buf);
                    p.rotation[c.node] = glm::quat(buf[3], buf[0], buf[1], buf[2]);
                    break;
                case GltfPath::Scale:
                    sample(s, t, false, buf);
                    p.scale[c.node] = {buf[0], buf[1], buf[2]};
                    break;
                case GltfPath::Weights:
                    p.weights[c.node].resize(size_t(s.components));
                    sample(s, t, false, p.weights[c.node].data());
                    break;
            }
        }
    }
    update_world(p);
    return p;
}

void GltfPoser::update_world(GltfNodePose& p) const {
    const GltfAsset& a = *m_asset;
    for (int i : a.order) {
        const GltfNode& node = a.nodes[i];
        glm::mat4 local;
        if (node.has_matrix) {
            local = node.matrix;
        } else {
            // T·R·S built directly: the rotation's columns scaled, then the translation.
            const glm::mat3 r = glm::mat3_cast(p.rotation[i]);
            local = glm::mat4(
                glm::vec4(r[0] * p.scale[i].x, 0.0f), glm::vec4(r[1] * p.scale[i].y, 0.0f),
                glm::vec4(r[2] * p.scale[i].z, 0.0f), glm::vec4(p.translation[i], 1.0f));
        }
        p.world[i] = node.parent >= 0 ? p.world[node.parent] * local : local;
    }
}

GltfNodePose GltfPoser::blend(const GltfNodePose& from, const GltfNodePose& to, float w) const {
    MSTAMP_CHECK(from.translation.size() == to.translation.size());
    GltfNodePose p = to;
    for (size_t i = 0; i < p.translation.size(); ++i) {
        p.translation[i] = glm::mix(from.translation[i], to.translation[i], w);
        p.scale[i] = glm::mix(from.scale[i], to.scale[i], w);
        p.rotation[i] = glm::normalize(glm::slerp(from.rotation[i], to.rotation[i], w));
        for (size_t k = 0; k < p.weights[i].size() && k < from.weights[i].size(); ++k)
            p.weights[i][k] = from.weights[i][k] + w * (to.weights[i][k] - from.weights[i][k]);
    }
    update_world(p);
    return p;
}

Mesh GltfPoser::rest() const { return pose(-1, 0.0); }

Mesh GltfPoser::pose(int animation, double time_seconds) const {
    Mesh out;
    pose_into(animation, time_seconds, out);
    return out;
}

Mesh GltfPoser::pose(const std::string& clip, double time_seconds, const Playback& playback) const {
    const int index = m_asset->animation_index(clip);
    return pose(index, clip_time(time_seconds, m_asset->animations[index].duration, playback));
}

void GltfPoser::pose_into(int animation, double time_seconds, Mesh& out) const {
    pose_into(node_pose(animation, time_seconds), out);
}

Mesh GltfPoser::pose(const GltfNodePose& np) const {
    Mesh out;
    pose_into(np, out);
    return out;
}

void GltfPoser::pose_into(const GltfNodePose& np, Mesh& out) const {
    const GltfAsset& a = *m_asset;
    out.positions.resize(m_vertex_count);
    out.normals.resize(m_vertex_count);
    if (m_has_tangents)
        out.tangents.resize(m_vertex_count, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    else
        out.tangents.clear();
    out.uvs = m_static.uvs;
    out.colors = m_static.colors;
    out.triangles = m_static.triangles;
    out.parts = m_static.parts;

    std::vector<glm::vec3> pos, nrm, tan;
    std::vector<glm::mat4> joint_matrices;
    for (const DrawItem& item : m_items) {
        const GltfNode& node = a.nodes[item.node];
        const GltfMesh& mesh = a.meshes[node.mesh];
        const std::vector<float>& weights = np.weights[item.node];
        const bool skinned = node.skin >= 0;
        if (skinned) {
            // Joint matrices: world(joint) · inverseBind. The skinned mesh node's own transform is
            // ignored, as glTF 2.0 §3.7.3 requires.
            const GltfSkin& skin = a.skins[node.skin];
            joint_matrices.resize(skin.joints.size());
            for (size_t j = 0; j < skin.joints.size(); ++j)
                joint_matrices[j] = np.world[skin.joints[j]] * skin.inverse_bind_matrices[j];
        }
        const glm::mat4& world = np.world[item.node];
        const glm::mat3 world_normal = normal_matrix(glm::mat3(world));
        uint32_t base = item.first_vertex;
        for (const GltfPrimitive& prim : mesh.primitives) {
            const size_t n = prim.positions.size();
            pos = prim.positions;
            const bool has_normals = !prim.normals.empty();
            const bool has_tangents = !prim.tangents.empty();
            if (has_normals) nrm = prim.normals;
            if (has_tangents) {
                tan.resize(n);
                for (size_t i = 0; i < n; ++i) tan[i] = glm::vec3(prim.tangents[i]);
            }
            for (size_t t = 0; t < prim.targets.size() && t < weights.size(); ++t) {
                const float w = weights[t];
                if (w == 0.0f) continue;
                const GltfMorphTarget& target = prim.targets[t];
                for (size_t i = 0; i < target.positions.size(); ++i)
                    pos[i] += w * target.positions[i];
                if (has_normals)
                    for (size_t i = 0; i < target.normals.size(); ++i)
                        nrm[i] += w * target.normals[i];
                if (has_tangents)
                    for (size_t i = 0; i < target.tangents.size(); ++i)
                        tan[i] += w * target.tangents[i];
            }
            if (skinned) {
                for (size_t i = 0; i < n; ++i) {
                    const glm::u16vec4 j = prim.joints[i];
                    const glm::vec4 w = prim.weights[i];
                    const glm::mat4 m = w.x * joint_matrices[j.x] + w.y * joint_matrices[j.y] +
                                        w.z * joint_matrices[j.z] + w.w * joint_matrices[j.w];
                    out.positions[base + i] = glm::vec3(m * glm::vec4(pos[i], 1.0f));
                    if (has_normals || has_tangents) {
                        const glm::mat3 m3(m);
                        if (has_normals)
                            out.normals[base + i] = safe_normalize(normal_matrix(m3) * nrm[i]);
                        if (has_tangents)
                            out.tangents[base + i] =
                                glm::vec4(safe_normalize(m3 * tan[i]), prim.tangents[i].w);
                    }
                }
            } else {
                const glm::mat3 w3(world);
                for (size_t i = 0; i < n; ++i) {
                    out.positions[base + i] = glm::vec3(world * glm::vec4(pos[i], 1.0f));
                    if (has_normals) out.normals[base + i] = safe_normalize(world_normal * nrm[i]);
                    if (has_tangents)
                        out.tangents[base + i] =
                            glm::vec4(safe_normalize(w3 * tan[i]), prim.tangents[i].w);
                }
            }
            if (!has_normals) {
                // Flat-free smooth normals from the posed triangles of this primitive.
                std::vector<glm::vec3> local(out.positions.begin() + base,
                                             out.positions.begin() + base + n);
                const std::vector<glm::vec3> computed = vertex_normals(local, prim.triangles);
                std::copy(computed.begin(), computed.end(), out.normals.begin() + base);
            }
            base += uint32_t(n);
        }
    }
}

}  // namespace mstamp::core
