// Stamp export: placements → baked per-frame meshes, or one glTF scene with per-stamp nodes.
#include "scenes/stamp_export.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "core/error.h"
#include "core/io/gltf_pose.h"
#include "render/shot_frame.h"
#include "stamps/gltf_brush.h"

namespace mstamp::scenes {

namespace {

/// The pose the renderer draws for a placement (ShotAssembler: clip time clamped, Once).
stamps::PoseKey render_key(const stamps::Brush& brush, const render::StampPlacement& p) {
    const core::Playback clamped{core::PlayMode::Once, 0.0};
    return brush.key(p.clip, p.clip_time_seconds, clamped, p.params);
}

/// The clip time a glTF brush is posed at for `key` (GltfBrush::pose).
double gltf_key_time(const stamps::GltfBrush& brush, const stamps::PoseKey& key) {
    if (key.clip < 0) return 0.0;
    return std::min(brush.key_time(key),
                    double(brush.asset().animations.at(size_t(key.clip)).duration));
}

/// The frame's stamps of `layer` (all when empty) and their placements, index-aligned.
struct FrameStamps {
    std::vector<const stamps::StampInstance*> stamps;
    std::vector<render::StampPlacement> placements;
};

FrameStamps frame_stamps(const stamps::StampSet& set, int frame, const ShotBrushes& brushes,
                         const std::string& layer, const std::string& where) {
    FrameStamps out;
    auto it = std::lower_bound(set.frames.begin(), set.frames.end(), frame,
                               [](const stamps::StampFrame& f, int n) { return f.frame < n; });
    if (it == set.frames.end() || it->frame != frame) return out;
    std::vector<render::StampPlacement> all =
        place_stamps(set, frame, brushes, MotionBlurDesc{}, where);
    const std::span<const stamps::StampInstance> instances = set.stamps_of(*it);
    MSTAMP_CHECK(all.size() == instances.size());
    for (size_t i = 0; i < instances.size(); ++i) {
        if (!layer.empty() && set.name(instances[i].layer) != layer) continue;
        out.stamps.push_back(&instances[i]);
        out.placements.push_back(std::move(all[i]));
    }
    return out;
}

bool is_drawn(const render::StampPlacement& p) { return p.opacity > 0.0f; }

using KeyTuple = std::tuple<int32_t, int64_t, std::array<int32_t, stamps::kMaxBrushParams>>;
KeyTuple tuple_of(const stamps::PoseKey& k) { return {k.clip, k.time_step, k.params}; }

/// glTF quaternion order (x, y, z, w), on the same hemisphere as `previous` so that LINEAR keys
/// interpolate the short way in every reader.
void push_rotation(std::vector<float>& out, glm::quat q) {
    q = glm::normalize(q);
    if (out.size() >= 4) {
        const float* p = out.data() + out.size() - 4;
        if (p[0] * q.x + p[1] * q.y + p[2] * q.z + p[3] * q.w < 0.0f) q = -q;
    }
    out.insert(out.end(), {q.x, q.y, q.z, q.w});
}

void push3(std::vector<float>& out, const glm::vec3& v) { out.insert(out.end(), {v.x, v.y, v.z}); }

/// One exported stamp: a (layer, id, brush) and its placement on each frame of the selection.
struct Track {
    std::string layer;
    int id = 0;
    int cluster = 0;
    int brush = 0;
    std::vector<const stamps::StampInstance*> stamps;  ///< per frame; nullptr where absent
    std::vector<render::StampPlacement> placements;    ///< per frame (meaningful where present)
    bool is_visible(size_t k) const { return stamps[k] && is_drawn(placements[k]); }
};

/// The frame whose pose a hidden frame `k` holds: the last visible one before it, else the
/// first visible one after it.
size_t held_frame(const Track& t, size_t k) {
    for (size_t j = k + 1; j-- > 0;)
        if (t.is_visible(j)) return j;
    for (size_t j = k; j < t.stamps.size(); ++j)
        if (t.is_visible(j)) return j;
    return k;
}

class GltfBuilder {
  public:
    GltfBuilder(const stamps::StampSet& set, const ShotBrushes& brushes, const ExportSelection& sel)
        : m_set(set), m_brushes(brushes), m_sel(sel) {
        const int n = sel.frames.second - sel.frames.first + 1;
        for (int k = 0; k < n; ++k) m_times.push_back(float(double(k) / set.fps));
    }

    void add_frame(size_t k, FrameStamps frame) {
        for (size_t i = 0; i < frame.stamps.size(); ++i) {
            const stamps::StampInstance& s = *frame.stamps[i];
            const auto key = std::make_tuple(m_set.name(s.layer), s.id, frame.placements[i].brush);
            auto [it, is_new] = m_track_of.emplace(key, m_tracks.size());
            if (is_new) {
                Track t;
                t.layer = m_set.name(s.layer);
                t.id = s.id;
                t.cluster = s.cluster;
                t.brush = frame.placements[i].brush;
                t.stamps.assign(m_times.size(), nullptr);
                t.placements.resize(m_times.size());
                m_tracks.push_back(std::move(t));
            }
            Track& t = m_tracks[it->second];
            t.stamps[k] = &s;
            t.placements[k] = std::move(frame.placements[i]);
        }
    }

    GltfExport build(const std::string& out_name) {
        GltfExport out;
        m_out = &out;
        out.asset.path = out_name;
        // A stamp of a brush that appears under several brushes gets the brush in its name.
        std::map<std::pair<std::string, int>, int> uses;
        for (const Track& t : m_tracks) ++uses[{t.layer, t.id}];
        size_t partial_opacity = 0, tinted = 0;
        for (const Track& t : m_tracks) {
            std::string name = t.layer + "/" + std::to_string(t.id);
            if (uses[{t.layer, t.id}] > 1) name += "/" + m_brushes.names[size_t(t.brush)];
            const int node = add_track(t, name, &partial_opacity, &tinted);
            out.asset.roots.push_back(node);
        }
        out.stamp_nodes = m_tracks.size();
        out.asset.animations.push_back(std::move(m_animation));
        out.asset.animations.back().name = "shot";
        out.asset.animations.back().duration = m_times.back();
        core::finalize_hierarchy(out.asset);
        nlohmann::json scene = {{"mstamp",
                                 {{"fps", m_set.fps},
                                  {"first_frame", m_sel.frames.first},
                                  {"last_frame", m_sel.frames.second},
                                  {"layer", m_sel.layer}}}};
        out.extras.scene_extras_json = scene.dump();
        if (partial_opacity || tinted) {
            out.warning =
                "glTF has no per-instance opacity or tint: " + std::to_string(partial_opacity) +
                " stamp-frame(s) with 0 < opacity < 1 and " + std::to_string(tinted) +
                " with tint other than (1, 1, 1) are exported opaque and untinted; their per-frame "
                "values are in the extras (opacity, tint) of each stamp node";
        }
        return out;
    }

  private:
    int add_node(core::GltfNode node) {
        m_out->asset.nodes.push_back(std::move(node));
        return int(m_out->asset.nodes.size() - 1);
    }

    /// Adds a keyframe channel on every frame of the selection.
    void add_channel(int node, core::GltfPath path, core::GltfInterpolation interpolation,
                     int components, std::vector<float> values) {
        MSTAMP_CHECK(values.size() == m_times.size() * size_t(components));
        core::GltfSampler s;
        s.interpolation = interpolation;
        s.times = m_times;
        s.values = std::move(values);
        s.components = components;
        m_animation.samplers.push_back(std::move(s));
        m_animation.channels.push_back({int(m_animation.samplers.size() - 1), node, path});
    }

    int add_track(const Track& t, const std::string& name, size_t* partial_opacity,
                  size_t* tinted) {
        const stamps::Brush& brush = *m_brushes.brushes[size_t(t.brush)];
        const glm::vec3 pivot = brush.frame().pivot;
        const size_t n = m_times.size();
        std::vector<float> translation, rotation, scale;
        nlohmann::json opacity = nlohmann::json::array(), tint = nlohmann::json::array();
        bool has_opacity = false, has_tint = false;
        int first = -1, last = -1;
        for (size_t k = 0; k < n; ++k) {
            const stamps::StampInstance* s = t.stamps[held_frame(t, k)];
            if (!s) s = t.stamps[k];
            if (!s) {
                // Absent on every frame where it could be held: cannot happen for a track, which
                // exists because the stamp is on some frame; hold the first frame it is on.
                for (const stamps::StampInstance* any : t.stamps)
                    if (any && !s) s = any;
            }
            // T(p) · R(q) · S(s) · T(-pivot) is the node TRS with translation p - R(s ⊙ pivot).
            const glm::quat q = glm::normalize(s->orientation);
            push3(translation, s->position - q * (s->scale * pivot));
            push_rotation(rotation, q);
            const bool visible = t.is_visible(k);
            push3(scale, visible ? s->scale : glm::vec3(0.0f));
            if (t.stamps[k]) {
                const stamps::StampInstance& here = *t.stamps[k];
                if (first < 0) first = m_sel.frames.first + int(k);
                last = m_sel.frames.first + int(k);
                const float o = std::clamp(here.opacity, 0.0f, 1.0f);
                opacity.push_back(o);
                tint.push_back({here.tint.x, here.tint.y, here.tint.z});
                if (o > 0.0f && o < 1.0f) {
                    has_opacity = true;
                    ++*partial_opacity;
                }
                if (here.tint != glm::vec3(1.0f)) {
                    has_tint = true;
                    ++*tinted;
                }
            } else {
                opacity.push_back(nullptr);
                tint.push_back(nullptr);
            }
        }
        core::GltfNode node;
        node.name = name;
        const int index = add_node(node);
        add_channel(index, core::GltfPath::Translation, core::GltfInterpolation::Linear, 3,
                    std::move(translation));
        add_channel(index, core::GltfPath::Rotation, core::GltfInterpolation::Linear, 4,
                    std::move(rotation));
        add_channel(index, core::GltfPath::Scale, core::GltfInterpolation::Step, 3,
                    std::move(scale));
        nlohmann::json extras = {
            {"layer", t.layer},       {"stamp_id", t.id},
            {"cluster", t.cluster},   {"brush", m_brushes.names[size_t(t.brush)]},
            {"brush_index", t.brush}, {"first_frame", first},
            {"last_frame", last}};
        if (has_opacity) extras["opacity"] = opacity;
        if (has_tint) extras["tint"] = tint;
        m_out->extras.node_extras_json[index] = extras.dump();

        std::vector<int> children;
        const auto* gltf = dynamic_cast<const stamps::GltfBrush*>(&brush);
        if (gltf && !reshapes(t, brush)) {
            children = add_gltf_brush(t, *gltf, name);
        } else {
            // A glTF brush that a shader bends, stretches, blends or re-weights cannot be
            // a skinned copy of the asset: its poses are baked like a procedural brush's,
            // with the asset's materials.
            if (gltf) {
                copy_brush_assets(t.brush, gltf->asset());
                ++m_out->reshaped_stamps;
            }
            children = add_baked_poses(t, brush, name);
        }
        m_out->asset.nodes[size_t(index)].children = children;
        return index;
    }

    /// Whether any frame of `t` poses its brush with deformers, a clip blend or morph weight
    /// overrides: what a skin and its baked clip cannot express.
    bool reshapes(const Track& t, const stamps::Brush& brush) const {
        for (size_t k = 0; k < m_times.size(); ++k) {
            if (!t.is_visible(k)) continue;
            const stamps::PoseKey key = render_key(brush, t.placements[k]);
            if (key.blend_clip >= 0 || key.morph_target[0] >= 0) return true;
            for (int32_t v : key.params)
                if (v != 0) return true;
        }
        return false;
    }

    /// The first mesh, material and image index of glTF brush `b` in the output (copied once).
    struct BrushCopy {
        int meshes = 0;
        int materials = 0;
        bool is_copied = false;
    };

    int copy_brush_assets(int b, const core::GltfAsset& a) {
        BrushCopy& c = m_copies[b];
        if (c.is_copied) return c.meshes;
        core::GltfAsset& o = m_out->asset;
        const int materials = int(o.materials.size()), images = int(o.images.size());
        c.meshes = int(o.meshes.size());
        c.materials = materials;
        c.is_copied = true;
        for (core::GltfImage image : a.images) o.images.push_back(std::move(image));
        for (core::GltfMaterial m : a.materials) {
            for (core::GltfTextureRef* r : {&m.base_color_texture, &m.metallic_roughness_texture,
                                            &m.normal_texture, &m.emissive_texture})
                if (r->is_present()) r->image += images;
            o.materials.push_back(std::move(m));
        }
        for (core::GltfMesh m : a.meshes) {
            for (core::GltfPrimitive& p : m.primitives)
                if (p.material >= 0) p.material += materials;
            o.meshes.push_back(std::move(m));
        }
        return c.meshes;
    }

    std::vector<int> add_gltf_brush(const Track& t, const stamps::GltfBrush& brush,
                                    const std::string& name) {
        const core::GltfAsset& a = brush.asset();
        const int mesh_base = copy_brush_assets(t.brush, a);
        const size_t n = m_times.size();
        // The default scene's nodes, copied under the stamp node.
        std::map<int, int> copy_of;
        for (size_t i = 0; i < a.scene_node_count; ++i) {
            const int src = a.order[i];
            const core::GltfNode& from = a.nodes[size_t(src)];
            core::GltfNode node;
            node.name = name + "/" + (from.name.empty() ? "node" + std::to_string(src) : from.name);
            node.mesh = from.mesh >= 0 ? from.mesh + mesh_base : -1;
            node.translation = from.translation;
            node.rotation = from.rotation;
            node.scale = from.scale;
            node.has_matrix = from.has_matrix;
            node.matrix = from.matrix;
            node.weights = from.weights;
            copy_of[src] = add_node(node);
        }
        for (const auto& [src, dst] : copy_of) {
            const core::GltfNode& from = a.nodes[size_t(src)];
            std::vector<int> children;
            for (int c : from.children) children.push_back(copy_of.at(c));
            m_out->asset.nodes[size_t(dst)].children = children;
            if (from.skin >= 0) {
                const core::GltfSkin& skin = a.skins[size_t(from.skin)];
                core::GltfSkin copy = skin;
                copy.name = name + "/" + skin.name;
                for (int& j : copy.joints) {
                    auto it = copy_of.find(j);
                    if (it == copy_of.end())
                        throw Error(a.path,
                                    "skin '" + skin.name + "': joint node " + std::to_string(j) +
                                        " is outside the default scene and cannot be exported");
                    j = it->second;
                }
                if (copy.skeleton >= 0)
                    copy.skeleton = copy_of.count(copy.skeleton) ? copy_of[copy.skeleton] : -1;
                m_out->asset.skins.push_back(std::move(copy));
                m_out->asset.nodes[size_t(dst)].skin = int(m_out->asset.skins.size() - 1);
            }
        }
        // What any clip of the brush animates, baked per frame at the renderer's pose.
        std::set<std::pair<int, core::GltfPath>> animated;
        for (const core::GltfAnimation& anim : a.animations)
            for (const core::GltfChannel& c : anim.channels)
                if (copy_of.count(c.node)) animated.emplace(c.node, c.path);
        if (!animated.empty()) {
            std::vector<core::GltfNodePose> poses;
            for (size_t k = 0; k < n; ++k) {
                const size_t h = t.stamps[held_frame(t, k)] ? held_frame(t, k) : k;
                const render::StampPlacement& p = t.placements[h];
                const stamps::PoseKey key = render_key(brush, p);
                poses.push_back(brush.poser().node_pose(key.clip, gltf_key_time(brush, key)));
            }
            for (const auto& [node, path] : animated) {
                std::vector<float> values;
                int components = 3;
                for (size_t k = 0; k < n; ++k) {
                    const core::GltfNodePose& np = poses[k];
                    switch (path) {
                        case core::GltfPath::Translation:
                            push3(values, np.translation[size_t(node)]);
                            break;
                        case core::GltfPath::Rotation:
                            components = 4;
                            push_rotation(values, np.rotation[size_t(node)]);
                            break;
                        case core::GltfPath::Scale:
                            push3(values, np.scale[size_t(node)]);
                            break;
                        case core::GltfPath::Weights: {
                            const core::GltfNode& from = a.nodes[size_t(node)];
                            const size_t targets =
                                from.mesh >= 0 ? a.meshes[size_t(from.mesh)].target_count() : 0;
                            components = int(targets);
                            std::vector<float> w = np.weights[size_t(node)];
                            w.resize(targets, 0.0f);
                            values.insert(values.end(), w.begin(), w.end());
                            break;
                        }
                    }
                }
                if (components == 0) continue;  // weights on a node without morph targets
                add_channel(copy_of.at(node), path, core::GltfInterpolation::Linear, components,
                            std::move(values));
            }
        }
        std::vector<int> roots;
        for (int r : a.roots)
            if (copy_of.count(r)) roots.push_back(copy_of.at(r));
        return roots;
    }

    /// A procedural brush: the distinct poses it takes, each a mesh shared between stamps.
    std::vector<int> add_baked_poses(const Track& t, const stamps::Brush& brush,
                                     const std::string& name) {
        const size_t n = m_times.size();
        std::map<int, std::vector<float>> visibility;  // output mesh → per-frame scale
        std::vector<int> order;
        for (size_t k = 0; k < n; ++k) {
            if (!t.is_visible(k)) continue;
            const stamps::PoseKey key = render_key(brush, t.placements[k]);
            const int mesh = baked_mesh(t.brush, brush, key);
            auto [it, is_new] = visibility.emplace(mesh, std::vector<float>(n * 3, 0.0f));
            if (is_new) order.push_back(mesh);
            std::fill_n(it->second.begin() + std::ptrdiff_t(3 * k), 3, 1.0f);
        }
        std::vector<int> children;
        for (size_t i = 0; i < order.size(); ++i) {
            core::GltfNode node;
            node.name = name + "/pose" + std::to_string(i);
            node.mesh = order[i];
            const int index = add_node(node);
            add_channel(index, core::GltfPath::Scale, core::GltfInterpolation::Step, 3,
                        std::move(visibility[order[i]]));
            children.push_back(index);
        }
        return children;
    }

    int baked_mesh(int b, const stamps::Brush& brush, const stamps::PoseKey& key) {
        auto [it, is_new] =
            m_baked.emplace(std::make_pair(b, tuple_of(key)), int(m_out->asset.meshes.size()));
        if (!is_new) return it->second;
        const core::Mesh mesh = brush.pose(key);
        core::GltfMesh gm;
        gm.name = m_brushes.names[size_t(b)] + " pose " + std::to_string(m_out->procedural_meshes);
        // One primitive per part keeps the parts' triangles apart; a procedural brush has no
        // materials of its own (the render section's stamp material draws it).
        std::vector<core::MeshPart> parts = mesh.parts;
        if (parts.empty()) parts.push_back({0, uint32_t(mesh.triangles.size()), -1});
        const auto copy = m_copies.find(b);
        for (const core::MeshPart& part : parts) {
            core::GltfPrimitive p;
            if (part.material >= 0 && copy != m_copies.end() && copy->second.is_copied)
                p.material = part.material + copy->second.materials;
            std::map<uint32_t, uint32_t> local;
            for (uint32_t tri = part.first_triangle;
                 tri < part.first_triangle + part.triangle_count; ++tri) {
                glm::uvec3 out;
                for (int c = 0; c < 3; ++c) {
                    const uint32_t v = mesh.triangles[tri][c];
                    auto [lit, added] = local.emplace(v, uint32_t(p.positions.size()));
                    if (added) {
                        p.positions.push_back(mesh.positions[v]);
                        if (!mesh.normals.empty()) p.normals.push_back(mesh.normals[v]);
                        if (!mesh.uvs.empty()) p.uvs.push_back(mesh.uvs[v]);
                    }
                    out[c] = lit->second;
                }
                p.triangles.push_back(out);
            }
            gm.primitives.push_back(std::move(p));
        }
        m_out->asset.meshes.push_back(std::move(gm));
        ++m_out->procedural_meshes;
        return it->second;
    }

    const stamps::StampSet& m_set;
    const ShotBrushes& m_brushes;
    const ExportSelection& m_sel;
    std::vector<float> m_times;
    std::map<std::tuple<std::string, int, int>, size_t> m_track_of;
    std::vector<Track> m_tracks;
    std::map<int, BrushCopy> m_copies;
    std::map<std::pair<int, KeyTuple>, int> m_baked;
    core::GltfAnimation m_animation;
    GltfExport* m_out = nullptr;
};

}  // namespace

BakedFrame bake_frame(const stamps::StampSet& set, int frame, const ShotBrushes& brushes,
                      const std::string& layer, const std::string& where) {
    BakedFrame out;
    out.geometry.frame = frame;
    const FrameStamps fs = frame_stamps(set, frame, brushes, layer, where);
    for (size_t i = 0; i < fs.stamps.size(); ++i) {
        const render::StampPlacement& p = fs.placements[i];
        if (!is_drawn(p)) continue;
        const stamps::Brush& brush = *brushes.brushes[size_t(p.brush)];
        const core::Mesh mesh = brush.pose(render_key(brush, p));
        const uint32_t base = uint32_t(out.geometry.positions.size());
        const glm::mat3 normal = glm::inverseTranspose(glm::mat3(p.transform));
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            out.geometry.positions.push_back(
                glm::vec3(p.transform * glm::vec4(mesh.positions[v], 1.0f)));
            glm::vec3 nv =
                v < mesh.normals.size() ? normal * mesh.normals[v] : glm::vec3(0.0f, 1.0f, 0.0f);
            const float len = glm::length(nv);
            out.geometry.normals.push_back(len > 0.0f ? nv / len : glm::vec3(0.0f, 1.0f, 0.0f));
            out.stamp_ids.push_back(fs.stamps[i]->id);
            out.brushes.push_back(p.brush);
            out.clusters.push_back(fs.stamps[i]->cluster);
        }
        for (const glm::uvec3& t : mesh.triangles)
            out.geometry.triangles.push_back(t + glm::uvec3(base));
    }
    return out;
}

GltfExport export_gltf(const stamps::StampSet& set, const ShotBrushes& brushes,
                       const ExportSelection& selection, const std::string& where) {
    MSTAMP_CHECK(selection.frames.first <= selection.frames.second);
    GltfBuilder builder(set, brushes, selection);
    for (int f = selection.frames.first; f <= selection.frames.second; ++f)
        builder.add_frame(size_t(f - selection.frames.first),
                          frame_stamps(set, f, brushes, selection.layer, where));
    return builder.build(where);
}

}  // namespace mstamp::scenes
