// Plain records describing a scene to render: camera, geometry, materials, lights, settings.
// Built by code (tests, benchmarks) or by the scene loader; validated when a Scene is built.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/camera.h"
#include "render/display.h"

namespace mstamp::render {

/// A surface material. `Lambert` reads base_color; `MetallicRoughness` follows glTF 2.0
/// (base colour × texture, metallic and roughness × the texture's B and G channels);
/// `Dielectric` reads ior, roughness and absorption. Every kind may emit and be partly opaque.
struct MaterialDesc {
    enum class Type { Lambert, MetallicRoughness, Dielectric };
    std::string name;
    Type type = Type::Lambert;
    glm::vec3 base_color{0.8f};
    std::string base_color_texture;          ///< sRGB image (8-bit) or linear (float); RGB(A)
    float metallic = 0;
    float roughness = 0.5f;
    std::string metallic_roughness_texture;  ///< linear; G = roughness, B = metallic
    float ior = 1.5f;                        ///< dielectric index inside (outside is 1)
    glm::vec3 absorption{0.0f};              ///< Beer–Lambert coefficient inside, per world unit
    glm::vec3 emission{0.0f};                ///< emitted radiance (W sr⁻¹ m⁻²), front side only
    std::string emission_texture;            ///< multiplies emission
    float opacity = 1;                       ///< × base-colour alpha; < 1 is stochastic transparency
};

/// A triangle mesh. Normals and uvs are optional (empty) or one per vertex. For motion blur,
/// `positions_close` holds the vertices at shutter close (`positions` at open), one per vertex,
/// or is empty for a still mesh; shading normals stay those of `positions`.
struct MeshDesc {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> positions_close;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> uvs;
    std::vector<glm::uvec3> triangles;
    int material = 0;
};

/// Spheres (particles), one material for the set.
struct SphereSetDesc {
    std::string name;
    std::vector<glm::vec3> centers;
    std::vector<float> radii;
    int material = 0;
};

/// Geometry placed by instances; its meshes and spheres are in the prototype's own space.
struct PrototypeDesc {
    std::string name;
    std::vector<MeshDesc> meshes;
    std::vector<SphereSetDesc> spheres;
};

/// One placement of a prototype: object-to-world transform, the ids written to the AOVs (and
/// reachable at a hit), and what the stamp does to its materials: `tint` multiplies the base
/// colour, `opacity` (in [0, 1]) multiplies the materials' opacity.
struct InstanceDesc {
    int prototype = 0;
    glm::mat4 transform{1.0f};
    int stamp_id = -1;
    int cluster_id = -1;
    int brush_id = -1;
    glm::vec3 tint{1.0f};
    float opacity = 1;
    /// Motion blur: `transform` holds at shutter open, `transform_close` at close; between them
    /// scale and translation move linearly and the rotation along the shortest arc (both must
    /// be scale-rotate-translate transforms, as stamps are).
    bool has_motion_blur = false;
    glm::mat4 transform_close{1.0f};
};

/// Static geometry of the shot (ground, obstacles) in world space, with its own materials.
struct SetDesc {
    std::vector<MaterialDesc> materials;
    std::vector<MeshDesc> meshes;
    std::vector<SphereSetDesc> spheres;
};

/// A distant light: `direction` is where its light travels (towards the scene), `irradiance`
/// the irradiance (W m⁻²) on a surface facing it; angular diameter 0 is a delta light.
struct SunDesc {
    glm::vec3 direction{-1, -2, -1};
    glm::vec3 color{1.0f};
    float irradiance = 3;
    float angular_diameter_degrees = 0.53f;
};

/// The light from infinitely far away, seen by rays that leave the scene.
struct EnvironmentDesc {
    enum class Type { None, Constant, Sky, Map };
    Type type = Type::None;
    glm::vec3 color{1.0f};             ///< Constant colour; Map multiplier
    glm::vec3 zenith{0.25f, 0.45f, 0.9f};   ///< Sky: colour straight up
    glm::vec3 horizon{0.8f, 0.85f, 0.95f};  ///< Sky: colour at the horizon
    glm::vec3 ground{0.3f, 0.28f, 0.25f};   ///< Sky: colour below the horizon
    std::string path;                  ///< Map: lat-long HDR/EXR (u along azimuth, v down from +y)
    float intensity = 1;
    float rotation_degrees = 0;        ///< Map: rotation about +y
};

/// How to render. Resolution and samples must be positive.
struct RenderSettings {
    int width = 64;
    int height = 64;
    int samples = 16;           ///< samples per pixel; with noise_target, the most a pixel takes
    /// Adaptive sampling (0: off, every pixel takes `samples`): a pixel stops taking samples
    /// once its estimated relative error (renderer.h) is at most this, in passes that double
    /// its count from min_samples up to `samples`.
    float noise_target = 0;
    int min_samples = 0;        ///< with noise_target: the first pass (0: max(8, samples / 16))
    uint32_t seed = 1;
    int max_depth = 8;          ///< maximum number of surface scattering events on a path
    int rr_depth = 3;           ///< Russian roulette from this depth on
    float clamp = 0;            ///< per-sample luminance clamp; 0 is off
    int tile_size = 16;
    bool show_progress = false; ///< progress bar on stderr when it is a terminal
    int frame = 0;              ///< written to the metadata
    bool cryptomatte = false;   ///< keep ranked id coverage per pixel (Film::stamp_coverage)
    /// Shadow rays pass through dielectrics (Scene::transmittance) instead of stopping there.
    bool transparent_shadows = false;
};

/// A whole scene for one frame.
struct SceneDesc {
    CameraDesc camera;
    std::vector<MaterialDesc> materials;
    /// How the materials' 8-bit colour textures decode to linear (nullptr: the sRGB formula).
    std::shared_ptr<const TextureDecoder> texture_decoder;
    std::vector<MeshDesc> meshes;
    std::vector<SphereSetDesc> spheres;
    std::vector<PrototypeDesc> prototypes;
    std::vector<InstanceDesc> instances;
    std::vector<SunDesc> suns;
    EnvironmentDesc environment;
    RenderSettings settings;
};

}  // namespace mstamp::render
