// Evaluating a glTF asset's animation at a time: keyframe sampling, node hierarchy, morph
// targets and skinning, giving a posed triangle mesh.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/io/gltf_asset.h"
#include "core/mesh.h"

namespace mstamp::core {

/// How a clip's time advances past its end.
enum class PlayMode {
    Loop,      ///< wraps around: t mod duration
    Once,      ///< clamps to [0, duration]
    PingPong,  ///< plays forward then backward, period 2·duration
    Hold,      ///< frozen at `Playback::hold_time` whatever the time
};

/// A play mode with the held time for PlayMode::Hold (seconds of clip time).
struct Playback {
    PlayMode mode = PlayMode::Loop;
    double hold_time = 0.0;
};

/// The clip-local time in [0, duration] that `time_seconds` maps to under `playback`.
double clip_time(double time_seconds, double duration, const Playback& playback);

/// Samples `sampler` at `time` into `out` (sampler.components floats), as glTF 2.0 specifies:
/// clamped outside the keyframes; LINEAR interpolates (spherically for rotations); STEP holds;
/// CUBICSPLINE uses Hermite tangents scaled by the keyframe interval. Rotations (x,y,z,w) come
/// out normalised.
void sample(const GltfSampler& sampler, float time, bool is_rotation, float* out);

/// Local TRS (or matrix) of each node after an animation was applied, plus morph weights.
struct GltfNodePose {
    std::vector<glm::vec3> translation;
    std::vector<glm::quat> rotation;
    std::vector<glm::vec3> scale;
    std::vector<std::vector<float>> weights;  ///< per node, the morph weights in effect
    std::vector<glm::mat4> world;             ///< node-to-asset transforms
};

/// Poses one asset. The asset is shared and never modified; a poser is safe to use from
/// several threads at once (every call keeps its state on the stack).
class GltfPoser {
  public:
    explicit GltfPoser(std::shared_ptr<const GltfAsset> asset);

    const GltfAsset& asset() const { return *m_asset; }

    /// The default-scene mesh at rest (no animation applied), in asset space.
    Mesh rest() const;
    /// The mesh with animation `animation` (-1: none) at clip time `time_seconds`, in asset space.
    Mesh pose(int animation, double time_seconds) const;
    /// Same, writing into `out` and reusing its storage.
    void pose_into(int animation, double time_seconds, Mesh& out) const;
    /// By clip name and play mode; throws mstamp::Error for an unknown clip
    /// ("fish.glb: animation 'swimm' not found; clips: swim, turn").
    Mesh pose(const std::string& clip, double time_seconds, const Playback& playback = {}) const;

    /// The node transforms and weights with animation `animation` (-1: none) at clip time `t`.
    GltfNodePose node_pose(int animation, double time_seconds) const;
    /// `from` and `to` mixed per node: translation and scale linearly, rotation by slerp,
    /// morph weights linearly; w = 0 gives `from`, 1 gives `to`. World transforms recomputed.
    GltfNodePose blend(const GltfNodePose& from, const GltfNodePose& to, float w) const;
    /// Recomputes `pose.world` from its local transforms.
    void update_world(GltfNodePose& pose) const;
    /// The mesh of a node pose (its weights as they stand), in asset space.
    Mesh pose(const GltfNodePose& pose) const;
    void pose_into(const GltfNodePose& pose, Mesh& out) const;

  private:
    /// A mesh instance of the default scene: a node with a mesh, its vertex range in the output.
    struct DrawItem {
        int node = 0;
        uint32_t first_vertex = 0;
    };

    std::shared_ptr<const GltfAsset> m_asset;
    std::vector<DrawItem> m_items;
    Mesh m_static;  ///< uvs, colours, triangles and parts: the same for every pose
    size_t m_vertex_count = 0;
    bool m_has_tangents = false;
};

}  // namespace mstamp::core
