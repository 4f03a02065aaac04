// Per-frame shot assembly: static set geometry built once, the frame's base geometry, and one
// instance per stamp referencing a prototype (BLAS) of its pose kept across frames.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "render/prototype_cache.h"
#include "render/scene.h"
#include "render/texture.h"
#include "stamps/brush.h"

namespace mstamp::render {

/// One stamp to draw on a frame (the stamp engine's StampInstance, resolved to indices).
struct StampPlacement {
    int brush = 0;                 ///< index into the assembler's brushes
    int clip = -1;                 ///< clip index of the brush, -1 for its rest pose
    double clip_time_seconds = 0;  ///< seconds into the clip (clamped to it)
    std::vector<double> params;    ///< procedural parameters in Brush::params() order (missing: defaults)
    int blend_clip = -1;           ///< a clip cross-faded from (-1: none), at blend_clip_time_seconds
    double blend_clip_time_seconds = 0;
    double blend_weight = 1;       ///< the weight of `clip`; blend_clip has 1 − it
    std::vector<std::pair<int, double>> morphs;  ///< (morph target index, weight) overrides
    glm::mat4 transform{1.0f};     ///< brush space → world (at shutter open with motion blur)
    bool has_motion_blur = false;  ///< when set, `transform_close` holds at shutter close
    glm::mat4 transform_close{1.0f};
    float opacity = 1;             ///< in [0, 1]; 0 draws nothing
    glm::vec3 tint{1.0f};          ///< multiplies the brush's base colours
    int stamp_id = -1;
    int cluster_id = -1;
};

/// What one frame's assembly did.
struct ShotFrameStats {
    size_t stamps = 0;  ///< instances placed
    size_t hidden = 0;  ///< stamps left out because their opacity is 0
    PrototypeFrameStats prototypes;
    double pose_seconds = 0;      ///< looking up, posing and building the prototypes
    double scene_seconds = 0;     ///< building the Scene (base geometry and the top level)
};

/// Turns a frame's stamps into a Scene. Keeps, across frames, the brushes' materials and
/// textures, the set prototype (built once, instanced with stamp and cluster id -1) and the
/// prototype cache. Scenes it returns refer to its materials: it must outlive them. One thread
/// assembles at a time (assemble() is not thread safe; it builds in parallel inside).
class ShotAssembler {
public:
    /// `brushes` (not owned) must outlive the assembler; their materials are mapped once
    /// (brush_materials) with `fallback` for parts without one. `budget_bytes` bounds the
    /// prototypes kept across frames; `texture_decoder` decodes colour textures (nullptr: sRGB).
    ShotAssembler(std::vector<const stamps::Brush*> brushes, SetDesc set, const MaterialDesc& fallback,
                  size_t budget_bytes = size_t(512) << 20,
                  std::shared_ptr<const TextureDecoder> texture_decoder = nullptr);
    ~ShotAssembler();

    /// The index of the brush named `name`, or -1.
    int brush_index(const std::string& name) const;
    const std::vector<const stamps::Brush*>& brushes() const { return m_brushes; }

    /// The scene of one frame: `frame` holds the camera, lights, settings and the frame's base
    /// geometry (meshes and spheres with its materials); the set and one instance per visible
    /// stamp are added (hit.brush_id is the stamp's brush index). Prototypes missing from the
    /// cache are posed and built in parallel. Throws mstamp::Error naming `where` and the
    /// stamp ("frame 12: stamps/3 (id 7): brush 5 does not exist (2 brushes)").
    std::unique_ptr<Scene> assemble(SceneDesc frame, std::span<const StampPlacement> stamps, const std::string& where,
                                    ShotFrameStats* stats = nullptr);

    const PrototypeCache& cache() const { return m_cache; }

private:
    struct BrushRecord {
        const stamps::Brush* brush = nullptr;
        std::vector<std::shared_ptr<const Material>> materials;  // fallback last
    };

    std::vector<const stamps::Brush*> m_brushes;
    TextureCache m_textures;
    std::vector<BrushRecord> m_records;
    std::shared_ptr<const Prototype> m_set;  // null when the set is empty
    PrototypeCache m_cache;
};

}  // namespace mstamp::render
