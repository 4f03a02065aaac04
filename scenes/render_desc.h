// Validated records of a scene's `render` section: camera, lights, materials, base and set
// geometry, settings, AOVs, motion blur and the output pattern.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/base_geometry.h"
#include "render/camera.h"
#include "render/display.h"
#include "render/scene_desc.h"

namespace mstamp::scenes {

/// Which channels a frame's EXR holds besides beauty R G B A.
struct AovSet {
    bool albedo = true;        ///< albedo.R/G/B
    bool normal = true;        ///< N.X/Y/Z
    bool depth = true;         ///< Z
    bool stamp_id = true;      ///< stamp_id
    bool cluster_id = true;    ///< cluster_id
    bool brush = true;         ///< brush (index into the shot's brushes)
    bool crypto_stamp = false; ///< Cryptomatte layer CryptoStamp (one name per stamp)
    bool crypto_brush = false; ///< Cryptomatte layer CryptoBrush (one name per brush)
    bool spp = false;          ///< spp: samples each pixel took (adaptive sampling)

    /// The names `aovs` accepts, in channel order.
    static const std::vector<std::string>& names();
};

/// The shutter, in frames relative to the frame rendered ([-0.25, 0.25]: a 180° shutter
/// centred on the frame). Off unless the scene asks for it.
struct MotionBlurDesc {
    bool enabled = false;
    double open = -0.25;
    double close = 0.25;
};

/// Everything `mstamp render` needs beyond the layers.
/// Set geometry that changes every frame: a mesh sequence read at render time (the moving
/// colliders the input simulation wrote, `render.set` item `{"type": "colliders"}`).
struct AnimatedSetDesc {
    std::string pattern;              ///< absolute frame pattern of PLY/OBJ meshes
    render::MaterialDesc material;
    std::string where;                ///< "scene.json:/render/set/2"
};

struct RenderDesc {
    int width = 960;
    int height = 540;
    int samples = 64;
    float noise_target = 0;  ///< adaptive sampling's relative error target (0: off)
    int min_samples = 0;     ///< adaptive sampling's first pass (0: max(8, samples / 16))
    bool transparent_shadows = false;  ///< shadow rays pass through dielectrics
    uint32_t seed = 1;
    int max_depth = 8;
    float clamp = 0;
    /// Camera keys by frame number; a still camera is one key.
    std::vector<render::CameraKey> camera;
    std::vector<render::SunDesc> suns;
    render::EnvironmentDesc environment;
    /// Base animation: how it is drawn and its material (BaseDesc::material indexes a
    /// one-material list holding `base_material`).
    render::BaseDesc base;
    render::MaterialDesc base_material;
    /// Static set geometry (primitives, files and area-light quads) with its materials.
    render::SetDesc set;
    /// Set geometry read anew for every frame.
    std::vector<AnimatedSetDesc> animated_set;
    /// Material for brush parts that have none of their own.
    render::MaterialDesc stamp_material;
    AovSet aovs;
    MotionBlurDesc motion_blur;
    /// The view of 8-bit outputs (the contact sheet): `color` {config, display, view}.
    render::DisplayDesc display;
    std::string output;  ///< absolute frame pattern of the EXR files
    std::string where;   ///< "scene.json:/render"
};

}  // namespace mstamp::scenes
