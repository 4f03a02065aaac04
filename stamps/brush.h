// The motion-brush interface: an animated or parameterised asset posed by a quantised key.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/io/gltf_pose.h"
#include "core/mesh.h"
#include "stamps/deform.h"

namespace mstamp::stamps {

/// The most procedural parameters a brush may have (the size of a pose key).
constexpr size_t kMaxBrushParams = 6;
/// The most morph weights one pose may set.
constexpr size_t kMaxMorphOverrides = 4;
/// Quantisation of a blend weight and of morph weights (steps per unit).
constexpr double kBlendSteps = 32.0;
constexpr double kMorphSteps = 64.0;

/// Where a brush sits in its own space: what shaders need to place and scale it.
struct BrushFrame {
    glm::vec3 center{0.0f};  ///< centre of the rest-pose bounding box
    float radius = 0.0f;     ///< distance from `center` to the farthest rest-pose vertex
    glm::vec3 forward{0.0f, 0.0f, 1.0f};  ///< unit; glTF's +Z unless the asset says otherwise
    glm::vec3 up{0.0f, 1.0f, 0.0f};       ///< unit, orthogonal to forward
    glm::vec3 pivot{0.0f};                ///< the point that follows the stamp's position
    double forward_min = 0.0;  ///< the rest pose's extent along forward: min of position · forward
    double forward_max = 0.0;  ///< ... and its max (the deformers' [s0, s1])
};

/// A named clip and its length.
struct ClipInfo {
    std::string name;
    double duration_seconds = 0.0;
};

/// A procedural parameter: its default, its valid range and its quantisation step. Values
/// outside the range are clamped; `bend_axis` instead wraps a full turn.
struct ParamInfo {
    std::string name;
    double default_value = 0.0;
    double min = 0.0;
    double max = 1.0;
    double step = 1.0 / 64.0;
};

/// A quantised pose request; equal keys of one brush always give the same mesh.
struct PoseKey {
    int32_t clip = -1;      ///< clip index, -1 for none (rest pose, or a procedural brush)
    int64_t time_step = 0;  ///< clip time × the brush's pose rate, rounded
    std::array<int32_t, kMaxBrushParams> params{};  ///< parameter value / step, rounded
    int32_t blend_clip = -1;      ///< the clip blended from, -1 for none
    int64_t blend_time_step = 0;  ///< its time, quantised like time_step
    int32_t blend_weight = 0;     ///< the weight of `clip` × kBlendSteps, in (0, kBlendSteps)
    /// Morph weight overrides: target indices ascending (-1 ends the list), weights ×
    /// kMorphSteps.
    std::array<int32_t, kMaxMorphOverrides> morph_target{-1, -1, -1, -1};
    std::array<int32_t, kMaxMorphOverrides> morph_weight{};

    bool operator==(const PoseKey& o) const = default;
};

/// Everything a pose key is made from (Brush::key).
struct PoseRequest {
    int clip = -1;              ///< clip index, -1 for none
    double time_seconds = 0.0;  ///< mapped into the clip by `playback`
    core::Playback playback{};
    std::vector<double> params{};  ///< in params() order; missing trailing values: defaults
    int blend_clip = -1;            ///< a clip to cross-fade from, -1 for none
    double blend_time_seconds = 0.0;
    double blend_weight = 1.0;      ///< the weight of `clip` (clamped to [0, 1])
    std::vector<std::pair<int, double>> morphs{};  ///< (target index, weight), at most kMaxMorphOverrides
};

/// A motion brush. Implementations are immutable after construction, so a brush can be
/// posed from several threads at once. Every brush has a process-unique `id()` for caches.
class Brush {
  public:
    virtual ~Brush() = default;
    Brush(const Brush&) = delete;
    Brush& operator=(const Brush&) = delete;

    /// The brush's name ("fish", "spring"), used in messages.
    const std::string& name() const { return m_name; }
    uint64_t id() const { return m_id; }
    const BrushFrame& frame() const { return m_frame; }

    /// The clips (empty for a purely procedural brush).
    virtual std::vector<ClipInfo> clips() const { return {}; }
    /// The parameters, in key order: the brush's own (spring: coils, stretch, bend, twist,
    /// taper, bend_axis; petal/leaf: curl), then those of the deformers stretch, taper, twist,
    /// bend, bend_axis (stamps/deform.h) that it does not build itself. Every brush has all five.
    const std::vector<ParamInfo>& params() const { return m_params; }
    /// The index of clip `name`; throws mstamp::Error "fish.glb: animation 'swimm' not found;
    /// clips: swim, turn" when there is none.
    virtual int clip_index(const std::string& name) const;

    /// Clip times are quantised to this many poses per second (default 48).
    double pose_rate() const { return m_pose_rate; }
    void set_pose_rate(double poses_per_second);

    /// The key for clip `clip` (-1: none) at `time_seconds` under `playback`, with parameter
    /// values in `params()` order (missing trailing values take their defaults; values are
    /// clamped to their range, bend_axis wrapped into [-π, π) and set to 0 without a bend, so
    /// that every pose has one key).
    PoseKey key(int clip, double time_seconds, const core::Playback& playback = {},
                const std::vector<double>& param_values = {}) const;
    /// The key of `request`: times and parameters as above; a blend weight of `clip` rounds
    /// to steps of 1/32 (a weight of 1 is no blend, 0 the other clip's pose alone); morph
    /// weights (clamped to [-4, 4]) to steps of 1/64, sorted by target.
    PoseKey key(const PoseRequest& request) const;
    /// Morph targets by index ("" for an unnamed one); empty for a brush without any.
    virtual std::vector<std::string> morph_targets() const { return {}; }
    /// The index of morph target `target`: a name, or "#INDEX"; throws mstamp::Error listing
    /// the targets.
    int morph_index(const std::string& target) const;
    double key_blend_weight(const PoseKey& key) const;
    double key_morph_weight(const PoseKey& key, size_t i) const;
    /// Parameter values in key order from a name → value map; throws mstamp::Error naming the
    /// brush and the unknown parameter.
    std::vector<double> param_values(const std::map<std::string, double>& named) const;

    /// The posed mesh for `key`, in the brush's space: a pure function of the key. The
    /// brush's own shape (pose_shape), then the deformers it does not build itself; at their
    /// defaults the mesh is pose_shape's bit for bit.
    core::Mesh pose(const PoseKey& key) const;
    /// The deformation pose() applies after pose_shape() for `key` (identity when none).
    Deformation deformation(const PoseKey& key) const;
    /// The brush frame as the deformers use it (forward, up, pivot, rest extent).
    DeformFrame deform_frame() const;

    /// The clip time (seconds) and parameter values a key stands for.
    double key_time(const PoseKey& key) const { return double(key.time_step) / m_pose_rate; }
    double key_param(const PoseKey& key, size_t i) const;

  protected:
    /// `params`: the brush's own parameters; the deformer parameters it does not name are
    /// appended and applied by pose().
    explicit Brush(std::string name, std::vector<ParamInfo> params = {});
    /// The mesh for `key` before the appended deformers: a pure function of the key.
    virtual core::Mesh pose_shape(const PoseKey& key) const = 0;
    /// Sets the frame's centre, radius and extent along forward from the rest mesh (axes and
    /// pivot are kept, so set them first).
    void fit_frame(const core::Mesh& rest);
    /// Duration of clip `clip` in seconds (0 when there is none); used by key().
    virtual double clip_duration(int clip) const;

    BrushFrame m_frame;

  private:
    std::string m_name;
    uint64_t m_id;
    double m_pose_rate = 48.0;
    std::vector<ParamInfo> m_params;
    /// Index in m_params of each deformer pose() applies (stretch, taper, twist, bend,
    /// bend_axis), -1 where the brush builds it itself.
    std::array<int, 5> m_applied{-1, -1, -1, -1, -1};
    int m_bend = -1, m_bend_axis = -1;  ///< indices of bend and bend_axis, own or appended
};

/// Opens a brush by name or path: "spring", "petal", "leaf", or a .gltf/.glb file.
/// Throws mstamp::Error naming the spec for anything else.
std::unique_ptr<Brush> open_brush(const std::string& spec);

}  // namespace mstamp::stamps
