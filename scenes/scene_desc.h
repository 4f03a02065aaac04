// Validated records of a scene file (mstamp.scene/1), before any object is built.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/tracks.h"
#include "scenes/render_desc.h"
#include "stamps/lua_shader.h"

namespace mstamp::scenes {

/// The frame range and rate of a shot.
struct FramesDesc {
    int start = 1;
    int end = 1;
    double fps = 24.0;
};

/// A shipped simulation run on demand and cached (`input.simulate`).
struct SimulateDesc {
    std::string kind;     ///< "cloth" or "fluid"
    std::string config;   ///< absolute path of the scenario config
    double scale = 1.0;   ///< resolution scale passed to the simulator
    std::string cache;    ///< absolute folder the frames are written to
};

/// The input animation.
struct InputDesc {
    std::string type;  ///< "mesh" or "particles"
    std::string path;  ///< absolute file pattern (or the simulation's output pattern)
    std::optional<SimulateDesc> simulate;
    std::string where;
};

/// A brush a layer's shader may use.
struct BrushDesc {
    std::string name;
    std::string path;        ///< absolute glTF path, empty for procedural brushes
    std::string procedural;  ///< "spring", "petal", ... when not a file
    std::optional<glm::vec3> forward;  ///< model-space axes; the asset's own when absent
    std::optional<glm::vec3> up;
    double pose_rate = 48.0;  ///< clip-time quantisation, poses per second
    std::string where;
};

/// The motion shader of a layer.
struct ShaderDesc {
    std::string path;         ///< absolute path of the .lua file
    std::vector<stamps::ShaderParam> params;  ///< `params.NAME` in the script
    std::string where;
};

/// Selection of the points a layer clusters: declarative rules or a Lua score script, with
/// optional hysteresis (`{"enter": RULE, "exit": RULE, "hold": FRAMES}`).
struct SelectDesc {
    std::string rule_json;     ///< the (enter) rule as JSON text, empty when selecting everything
    std::string rule_pointer;  ///< JSON pointer of the rule, for messages
    std::string exit_rule_json;  ///< the exit rule, empty without
    std::string exit_rule_pointer;
    int hold = 0;              ///< frames a point stays selected after enter last held
    std::string score_path;    ///< absolute path of a score script, empty without
    double score_threshold = 0.5;
    std::optional<double> score_exit_threshold;  ///< a selected point stays while score >= this
};

/// One layer: selection → clustering → shader with its brushes.
struct LayerDesc {
    std::string name;
    SelectDesc select;
    core::ClusterParams cluster;
    /// "file:/pointer" of `cluster.radius_px` when the radius is in pixels (cluster.screen is
    /// then filled from the render camera), empty for a world radius.
    std::string radius_px_where;
    std::vector<BrushDesc> brushes;
    ShaderDesc shader;
    std::string where;
};

/// A whole scene file.
struct SceneDesc {
    std::string path;  ///< the scene file
    std::string dir;   ///< folder relative paths resolve against
    FramesDesc frames;
    InputDesc input;
    std::vector<LayerDesc> layers;
    std::optional<RenderDesc> render;  ///< the "render" section, when the scene has one
    std::vector<std::string> warnings;
    std::vector<std::string> overrides;  ///< the `--set` overrides it was loaded with
};

/// The render camera of `render` as the clustering sees it (ClusterParams::screen): its pose
/// and field of view at every frame first..last (keys interpolated), and the image height.
core::ScreenCamera screen_camera(const RenderDesc& render, int first, int last);

/// Reads and validates a scene file. Every error found is listed at once, each with the file
/// and JSON pointer (`scene.json:/layers/0/cluster/radius: must be > 0, got -1`), in one
/// mstamp::Error; nothing is run.
/// `overrides` ("/render/samples=4", "/input/simulate/scale=0.2") replace values of the file,
/// JSON pointer = JSON value (or a plain string), before validation.
SceneDesc load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace mstamp::scenes
