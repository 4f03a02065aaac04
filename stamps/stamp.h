// Stamp instances: what the motion shaders produce, per frame, for the renderer.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace mstamp::stamps {

/// Index of a name (layer, brush, clip or param name) in StampSet::names; 0 is "".
using NameId = uint32_t;

/// One named number a shader set in stamp.params (a brush deformation: stretch, bend...).
struct StampParam {
    NameId name = 0;
    double value = 0.0;
    bool operator==(const StampParam&) const = default;
};

/// One motion stamp on one frame: which brush pose to draw and where. World space; the
/// transform applies scale, then orientation, then translation to the brush's model space.
/// Plain data (names are ids into the set's name table) so millions of them stay compact.
struct StampInstance {
    int id = 0;       ///< stable across frames: one stamp per (layer, cluster)
    int cluster = 0;  ///< cluster id in the layer's tracks
    NameId layer = 0;
    NameId brush = 0;
    NameId clip = 0;          ///< 0: the brush's rest pose
    double clip_time = 0.0;   ///< seconds into the clip
    glm::vec3 position{0.0f};
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  ///< unit quaternion (w, x, y, z)
    glm::vec3 scale{1.0f};
    float opacity = 1.0f;
    glm::vec3 tint{1.0f};
    uint32_t params_begin = 0;  ///< first of this stamp's params in StampSet::params
    uint32_t params_count = 0;
    /// A cross-fade from another clip of the brush (stamp:play's `blend`): 0 for none; else
    /// that clip at `blend_clip_time` seconds weighs 1 − blend_weight and `clip` blend_weight.
    NameId blend_clip = 0;
    double blend_clip_time = 0.0;
    float blend_weight = 1.0f;
    uint32_t morph_begin = 0;  ///< first of this stamp's morph weights in StampSet::morphs
    uint32_t morph_count = 0;  ///< (names: target names, or "#INDEX")

    bool operator==(const StampInstance&) const = default;
};

/// One frame: its stamps are StampSet::stamps[first, first + count), ordered by layer, then
/// by cluster.
struct StampFrame {
    int frame = 0;
    uint32_t first = 0;
    uint32_t count = 0;

    bool operator==(const StampFrame&) const = default;
};

/// Every frame's stamps (format mstamp.stamps/1), frames ascending. The stamps of all
/// frames sit in one array, frame after frame, and their params in another (each stamp's
/// params sorted by name), so a shot's millions of stamps are a few large allocations.
struct StampSet {
    double fps = 24.0;
    std::vector<std::string> names{""};  ///< the names ids refer to; names[0] is ""
    std::vector<StampFrame> frames;
    std::vector<StampInstance> stamps;
    std::vector<StampParam> params;
    std::vector<StampParam> morphs;  ///< morph weights, like params (each stamp's sorted by name)

    const std::string& name(NameId id) const { return names.at(id); }
    /// The id of `name`, added to the table when new.
    NameId intern(std::string_view name) {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == name) return NameId(i);
        names.emplace_back(name);
        return NameId(names.size() - 1);
    }
    std::span<const StampInstance> stamps_of(const StampFrame& f) const { return {stamps.data() + f.first, f.count}; }
    std::span<const StampParam> params_of(const StampInstance& s) const {
        return {params.data() + s.params_begin, s.params_count};
    }
    std::span<const StampParam> morphs_of(const StampInstance& s) const {
        return {morphs.data() + s.morph_begin, s.morph_count};
    }
    /// Total number of stamp instances over all frames.
    size_t instance_count() const { return stamps.size(); }
    bool operator==(const StampSet&) const = default;
};

}  // namespace mstamp::stamps
