// Shot assembly: distinct poses of the frame's stamps looked up in the prototype cache, the
// missing ones posed and built in parallel, then one instance per stamp over them.
#include "render/shot_frame.h"

#include <chrono>
#include <unordered_map>

#include <glm/mat3x3.hpp>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/io/gltf_pose.h"
#include "render/brush_geometry.h"
#include "render/motion.h"

namespace mstamp::render {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

bool is_finite_matrix(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

}  // namespace

ShotAssembler::ShotAssembler(std::vector<const stamps::Brush*> brushes, SetDesc set, const MaterialDesc& fallback,
                             size_t budget_bytes, std::shared_ptr<const TextureDecoder> texture_decoder)
    : m_brushes(std::move(brushes)), m_textures(std::move(texture_decoder)), m_cache(budget_bytes) {
    for (size_t b = 0; b < m_brushes.size(); ++b) {
        MSTAMP_CHECK(m_brushes[b] != nullptr);
        BrushRecord rec;
        rec.brush = m_brushes[b];
        const std::vector<MaterialDesc> descs = brush_materials(*rec.brush, m_textures, fallback);
        for (size_t i = 0; i < descs.size(); ++i)
            rec.materials.push_back(std::make_shared<const Material>(
                descs[i], m_textures, "brushes/" + rec.brush->name() + "/materials/" + std::to_string(i)));
        m_records.push_back(std::move(rec));
    }
    if (!set.meshes.empty() || !set.spheres.empty()) {
        std::vector<std::shared_ptr<const Material>> materials;
        for (size_t i = 0; i < set.materials.size(); ++i)
            materials.push_back(std::make_shared<const Material>(set.materials[i], m_textures,
                                                                 "set/materials/" + std::to_string(i)));
        PrototypeDesc proto;
        proto.name = "set";
        proto.meshes = std::move(set.meshes);
        proto.spheres = std::move(set.spheres);
        m_set = std::make_shared<const Prototype>(std::move(proto), std::move(materials), "set");
    }
}

ShotAssembler::~ShotAssembler() = default;

int ShotAssembler::brush_index(const std::string& name) const {
    for (size_t i = 0; i < m_brushes.size(); ++i)
        if (m_brushes[i]->name() == name) return int(i);
    return -1;
}

std::unique_ptr<Scene> ShotAssembler::assemble(SceneDesc frame, std::span<const StampPlacement> stamps,
                                               const std::string& where, ShotFrameStats* stats) {
    const auto start = std::chrono::steady_clock::now();
    ShotFrameStats st;
    // Distinct poses in order of first use: slot s is shared prototype s (after the set).
    struct Slot {
        PrototypeKey key;
        int brush;
        std::shared_ptr<const Prototype> prototype;
    };
    std::vector<Slot> slots;
    std::unordered_map<PrototypeKey, int, PrototypeKeyHash> slot_of;
    std::vector<int> stamp_slot(stamps.size(), -1);
    const core::Playback clamped{core::PlayMode::Once, 0.0};
    m_cache.begin_frame();
    for (size_t i = 0; i < stamps.size(); ++i) {
        const StampPlacement& s = stamps[i];
        const std::string at = where + ": stamps/" + std::to_string(i) + " (id " + std::to_string(s.stamp_id) + ")";
        if (!(s.opacity >= 0 && s.opacity <= 1))
            throw Error(at, "opacity must be in [0, 1], got " + std::to_string(s.opacity));
        if (s.brush < 0 || size_t(s.brush) >= m_records.size())
            throw Error(at, "brush " + std::to_string(s.brush) + " does not exist (" + std::to_string(m_records.size()) +
                                " brushes)");
        if (s.opacity == 0) {
            ++st.hidden;
            continue;
        }
        const stamps::Brush& brush = *m_records[size_t(s.brush)].brush;
        const int clip_count = int(brush.clips().size());
        if (s.clip < -1 || s.clip >= clip_count)
            throw Error(at, "clip " + std::to_string(s.clip) + " does not exist in brush " + brush.name() + " (" +
                                std::to_string(clip_count) + " clips)");
        if (!std::isfinite(s.clip_time_seconds)) throw Error(at, "clip time is not finite");
        if (s.params.size() > brush.params().size())
            throw Error(at, std::to_string(s.params.size()) + " params for brush " + brush.name() + ", which has " +
                                std::to_string(brush.params().size()));
        for (double p : s.params)
            if (!std::isfinite(p)) throw Error(at, "a param is not finite");
        if (!is_finite_matrix(s.transform)) throw Error(at, "transform is not finite");
        if (std::abs(glm::determinant(glm::mat3(s.transform))) < 1e-20f) throw Error(at, "transform is singular");
        if (s.has_motion_blur) {
            if (!is_finite_matrix(s.transform_close)) throw Error(at, "shutter-close transform is not finite");
            decompose_trs(s.transform, at);
            decompose_trs(s.transform_close, at + " (shutter close)");
        }
        if (!std::isfinite(s.tint.x) || !std::isfinite(s.tint.y) || !std::isfinite(s.tint.z) ||
            std::min(s.tint.x, std::min(s.tint.y, s.tint.z)) < 0)
            throw Error(at, "tint must be finite and >= 0");
        if (s.blend_clip < -1 || s.blend_clip >= clip_count)
            throw Error(at, "blend clip " + std::to_string(s.blend_clip) + " does not exist in brush " + brush.name());
        if (!std::isfinite(s.blend_clip_time_seconds) || !std::isfinite(s.blend_weight))
            throw Error(at, "blend clip time or weight is not finite");
        if (s.morphs.size() > stamps::kMaxMorphOverrides)
            throw Error(at, std::to_string(s.morphs.size()) + " morph weights; a stamp takes at most " +
                                std::to_string(stamps::kMaxMorphOverrides));
        const size_t morph_targets = brush.morph_targets().size();
        for (size_t m = 0; m < s.morphs.size(); ++m) {
            if (s.morphs[m].first < 0 || size_t(s.morphs[m].first) >= morph_targets)
                throw Error(at, "morph target " + std::to_string(s.morphs[m].first) + " does not exist in brush " +
                                    brush.name());
            if (!std::isfinite(s.morphs[m].second)) throw Error(at, "a morph weight is not finite");
            for (size_t o = 0; o < m; ++o)
                if (s.morphs[o].first == s.morphs[m].first)
                    throw Error(at, "morph target " + std::to_string(s.morphs[m].first) + " is set twice");
        }
        stamps::PoseRequest request;
        request.clip = s.clip;
        request.time_seconds = s.clip_time_seconds;
        request.playback = clamped;
        request.params = s.params;
        request.blend_clip = s.blend_clip;
        request.blend_time_seconds = s.blend_clip_time_seconds;
        request.blend_weight = s.blend_weight;
        request.morphs = s.morphs;
        const PrototypeKey key{brush.id(), brush.key(request)};
        auto [it, is_new] = slot_of.emplace(key, int(slots.size()));
        if (is_new) slots.push_back(Slot{key, s.brush, m_cache.find(key)});
        stamp_slot[i] = it->second;
    }

    // Pose and build what the cache lacks, in parallel (each build is independent).
    std::vector<size_t> missing;
    for (size_t s = 0; s < slots.size(); ++s)
        if (!slots[s].prototype) missing.push_back(s);
    tbb::parallel_for(size_t(0), missing.size(), [&](size_t m) {
        Slot& slot = slots[missing[m]];
        const BrushRecord& rec = m_records[size_t(slot.brush)];
        const core::Mesh mesh = rec.brush->pose(slot.key.pose);
        const std::string name = rec.brush->name() + " clip " + std::to_string(slot.key.pose.clip) + " step " +
                                 std::to_string(slot.key.pose.time_step);
        slot.prototype = std::make_shared<const Prototype>(
            brush_prototype(mesh, int(rec.materials.size()) - 1, name), rec.materials, "brushes/" + name);
    });
    for (size_t m : missing) m_cache.insert(slots[m].key, slots[m].prototype);
    st.prototypes = m_cache.end_frame();
    st.pose_seconds = seconds_since(start);

    // The set first, then one prototype per slot; instances after those of `frame`.
    const auto scene_start = std::chrono::steady_clock::now();
    const int base = int(frame.prototypes.size());
    std::vector<std::shared_ptr<const Prototype>> shared;
    shared.reserve(slots.size() + 1);
    int first_slot = base;
    if (m_set) {
        shared.push_back(m_set);
        InstanceDesc inst;
        inst.prototype = base;
        frame.instances.push_back(inst);
        ++first_slot;
    }
    for (Slot& slot : slots) shared.push_back(std::move(slot.prototype));
    frame.instances.reserve(frame.instances.size() + stamps.size());
    for (size_t i = 0; i < stamps.size(); ++i) {
        if (stamp_slot[i] < 0) continue;
        const StampPlacement& s = stamps[i];
        InstanceDesc inst;
        inst.prototype = first_slot + stamp_slot[i];
        inst.transform = s.transform;
        inst.stamp_id = s.stamp_id;
        inst.cluster_id = s.cluster_id;
        inst.brush_id = s.brush;
        inst.tint = s.tint;
        inst.opacity = s.opacity;
        inst.has_motion_blur = s.has_motion_blur;
        inst.transform_close = s.transform_close;
        frame.instances.push_back(inst);
        ++st.stamps;
    }
    auto scene = std::make_unique<Scene>(std::move(frame), std::move(shared));
    st.scene_seconds = seconds_since(scene_start);
    if (stats) *stats = st;
    return scene;
}

}  // namespace mstamp::render
