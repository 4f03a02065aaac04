// Rendering a scene's frames: stamps placed as instances of posed brushes, the base animation,
// the set, lights and camera of the `render` section, written as EXR frames with their AOVs.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/io/sequence.h"
#include "render/image_io.h"
#include "render/prototype_cache.h"
#include "scenes/pipeline.h"
#include "scenes/scene_desc.h"
#include "stamps/stamp.h"

namespace mstamp::render {
class ShotAssembler;
struct StampPlacement;
}  // namespace mstamp::render

namespace mstamp::scenes {

/// Command-line overrides of the scene's render settings.
struct ShotOptions {
    std::optional<int> samples;
    std::optional<float> noise_target;  ///< --noise-target
    std::optional<std::pair<int, int>> resolution;
    std::string out_dir;  ///< replaces the folder of the output pattern when not empty
    bool show_progress = false;
};

/// What rendering one frame took.
struct FrameReport {
    int frame = 0;
    std::string path;
    size_t stamps = 0;
    size_t hidden = 0;
    render::PrototypeFrameStats prototypes;
    size_t base_triangles = 0;
    double assembly_seconds = 0;   ///< posing, prototypes and the top-level scene
    double surfacing_seconds = 0;  ///< base geometry (fluid surfacing)
    double render_seconds = 0;
};

/// The EXR path of `frame`: the scene's output pattern, in `out_dir` when that is not empty.
std::string frame_output_path(const RenderDesc& render, const std::string& out_dir, int frame);

/// Whether `path` holds a complete, readable EXR (what --resume skips).
bool is_complete_frame(const std::string& path);

/// The brush index of every (layer, brush) of a scene, in layer order then brush order.
struct ShotBrushes {
    std::vector<const stamps::Brush*> brushes;
    std::vector<std::string> layers;  ///< layer of each brush
    std::vector<std::string> names;   ///< name of each brush in its layer
    /// The index of brush `brush` of layer `layer`, or -1.
    int find(const std::string& layer, const std::string& brush) const;
};
ShotBrushes collect_brushes(const SceneDesc& scene, const std::vector<std::unique_ptr<LayerBrushes>>& loaded);

/// The stamps of `frame` as placements: brush index, clip index, parameter values and the
/// transform translate(position) · rotate(orientation) · scale(scale) · translate(-pivot).
/// With `blur`, the transform at shutter close comes from the same stamp on the neighbouring
/// frame (interpolated); a stamp that does not exist there is drawn without blur. Throws
/// mstamp::Error naming the stamp for an unknown brush, clip or parameter.
std::vector<render::StampPlacement> place_stamps(const stamps::StampSet& stamps, int frame, const ShotBrushes& brushes,
                                                 const MotionBlurDesc& blur, const std::string& where);

/// Renders the frames of one scene. Keeps the shot's brushes' prototypes across frames, so
/// frames should be rendered in order; any frame can be rendered alone.
class ShotRenderer {
public:
    /// `brushes` (not owned) and `stamps` must outlive the renderer. Throws mstamp::Error when
    /// the scene has no render section.
    ShotRenderer(const SceneDesc& scene, const std::vector<std::unique_ptr<LayerBrushes>>& brushes,
                 const stamps::StampSet& stamps, ShotOptions options);
    ~ShotRenderer();

    const RenderDesc& settings() const { return m_render; }

    /// The image of `frame` (beauty and the scene's AOVs); `input` supplies the base
    /// animation (unused when the base is hidden).
    render::Image render_frame(int frame, core::Sequence& input, FrameReport* report = nullptr);

    /// Renders `frame` and writes it atomically to its output path (creating the folder).
    FrameReport write_frame(int frame, core::Sequence& input);

private:
    const SceneDesc& m_scene;
    const stamps::StampSet& m_stamps;
    ShotOptions m_options;
    RenderDesc m_render;
    ShotBrushes m_brushes;
    std::shared_ptr<const render::TextureDecoder> m_texture_decoder;
    std::unique_ptr<render::ShotAssembler> m_assembler;
};

}  // namespace mstamp::scenes
