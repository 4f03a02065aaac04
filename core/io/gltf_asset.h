// The glTF 2.0 asset model: what a .gltf/.glb holds once decoded, free of any parser's types.
#pragma once

#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_precision.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <optional>
#include <string>
#include <vector>

namespace mstamp::core {

/// The largest number of joints a skin may have (JOINTS_0 indices must also stay below it).
constexpr size_t kGltfMaxJoints = 256;

/// A node of the scene graph. Its local transform is `matrix` when `has_matrix`, otherwise
/// T·R·S from translation, rotation (unit quaternion) and scale. Nodes with a matrix are never
/// animated (glTF 2.0 §3.7.2.1).
struct GltfNode {
    std::string name;
    int parent = -1;
    std::vector<int> children;
    int mesh = -1;
    int skin = -1;
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  ///< w, x, y, z
    glm::vec3 scale{1.0f};
    bool has_matrix = false;
    glm::mat4 matrix{1.0f};
    std::vector<float> weights;  ///< morph weights overriding the mesh's defaults (may be empty)
};

/// Per-vertex displacements of one morph target; empty arrays where the target omits them.
struct GltfMorphTarget {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec3> tangents;
};

/// One triangle list of a mesh (strips and fans are converted to lists on load).
struct GltfPrimitive {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  ///< empty when absent: computed on posing
    std::vector<glm::vec4> tangents;
    std::vector<glm::vec2> uvs;        ///< TEXCOORD_0
    std::vector<glm::vec4> colors;     ///< COLOR_0 as linear RGBA
    std::vector<glm::u16vec4> joints;  ///< JOINTS_0, indices into the skin's joints
    std::vector<glm::vec4> weights;    ///< WEIGHTS_0, normalised to sum 1 on load
    std::vector<glm::uvec3> triangles;
    int material = -1;
    std::vector<GltfMorphTarget> targets;
};

/// A mesh: primitives sharing one set of morph weights.
struct GltfMesh {
    std::string name;
    std::vector<GltfPrimitive> primitives;
    std::vector<float> weights;  ///< default morph weights, one per target
    std::vector<std::string> target_names;
    size_t target_count() const {
        return primitives.empty() ? 0 : primitives.front().targets.size();
    }
};

/// A skin: joints (node indices) and one inverse bind matrix each.
struct GltfSkin {
    std::string name;
    std::vector<int> joints;
    std::vector<glm::mat4> inverse_bind_matrices;
    int skeleton = -1;
};

enum class GltfInterpolation { Linear, Step, CubicSpline };
enum class GltfPath { Translation, Rotation, Scale, Weights };

/// A keyframe table. `values` holds `components` floats per key (LINEAR/STEP) or three such
/// groups per key — in-tangent, value, out-tangent — for CUBICSPLINE. Times strictly increase.
struct GltfSampler {
    GltfInterpolation interpolation = GltfInterpolation::Linear;
    std::vector<float> times;  ///< seconds
    std::vector<float> values;
    int components = 0;  ///< 3 (translation, scale), 4 (rotation x,y,z,w) or the morph target count
};

/// Drives one property of one node with a sampler.
struct GltfChannel {
    int sampler = 0;
    int node = 0;
    GltfPath path = GltfPath::Translation;
};

/// A named animation clip.
struct GltfAnimation {
    std::string name;
    std::vector<GltfSampler> samplers;
    std::vector<GltfChannel> channels;
    float duration = 0.0f;  ///< seconds: the latest keyframe time of any channel
};

/// A decoded texture image.
struct GltfImage {
    std::string name;
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;  ///< width·height·4 bytes, rows top to bottom
};

/// A reference from a material to an image.
struct GltfTextureRef {
    int image = -1;  ///< index into GltfAsset::images, -1 when absent
    int texcoord = 0;
    float scale = 1.0f;  ///< normal scale or occlusion strength
    bool is_present() const { return image >= 0; }
};

enum class GltfAlphaMode { Opaque, Mask, Blend };

/// A PBR metallic-roughness material.
struct GltfMaterial {
    std::string name;
    glm::vec4 base_color{1.0f};
    float metallic = 1.0f;
    float roughness = 1.0f;
    glm::vec3 emissive{0.0f};
    GltfTextureRef base_color_texture;
    GltfTextureRef metallic_roughness_texture;
    GltfTextureRef normal_texture;
    GltfTextureRef emissive_texture;
    GltfAlphaMode alpha_mode = GltfAlphaMode::Opaque;
    float alpha_cutoff = 0.5f;
    bool is_double_sided = false;
};

/// A whole glTF asset. Node indices in `roots` are the default scene's roots; `order` lists
/// every node reachable from a parentless node, parents first (the evaluation order), and its
/// first `scene_node_count` entries are the nodes of the default scene (the ones drawn).
struct GltfAsset {
    std::string path;  ///< the file it came from (for messages)
    std::vector<GltfNode> nodes;
    std::vector<GltfMesh> meshes;
    std::vector<GltfSkin> skins;
    std::vector<GltfAnimation> animations;
    std::vector<GltfMaterial> materials;
    std::vector<GltfImage> images;
    std::vector<int> roots;
    std::vector<int> order;
    size_t scene_node_count = 0;
    /// Optional brush frame from the default scene's extras ({"forward", "up", "pivot"}).
    std::optional<glm::vec3> forward;
    std::optional<glm::vec3> up;
    std::optional<glm::vec3> pivot;

    /// Index of the animation named `name`; throws mstamp::Error
    /// "fish.glb: animation 'swimm' not found; clips: swim, turn" when there is none.
    int animation_index(const std::string& name) const;
    /// The animation names, comma separated ("swim, turn"), for messages.
    std::string clip_list() const;
};

/// Recomputes every node's `parent`, `order` and `scene_node_count` from the children lists (and
/// `roots` when empty: all parentless nodes); throws mstamp::Error naming `asset.path` for a node
/// with two parents or a root that is somebody's child.
void finalize_hierarchy(GltfAsset& asset);

/// Checks the cross references (mesh, skin, material, joint, channel, image indices; channel
/// value counts; sampler times increasing). Throws mstamp::Error naming the file and object.
void validate(const GltfAsset& asset);

/// Reads a .gltf (external or embedded buffers, data URIs) or .glb file. Throws
/// mstamp::Error naming the file and the object for anything malformed or unsupported.
GltfAsset load_gltf(const std::string& path);

/// Parses glTF content held in memory; `path` names it in errors and resolves external URIs.
GltfAsset parse_gltf(const std::string& bytes, const std::string& path);

/// Encodes `asset` as binary glTF (.glb) with one embedded buffer and PNG images. The same
/// asset always gives the same bytes.
std::string encode_glb(const GltfAsset& asset);

/// Writes `encode_glb(asset)` to `path` atomically.
void write_glb(const std::string& path, const GltfAsset& asset);

}  // namespace mstamp::core
