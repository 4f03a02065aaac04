// Running a scene's stages: input → features → selection → clustering → motion shaders.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/cluster/cluster_sequence.h"
#include "core/io/sequence.h"
#include "core/tracks.h"
#include "scenes/scene_desc.h"
#include "stamps/brush.h"
#include "stamps/brush_catalog.h"
#include "stamps/stamp.h"

namespace mstamp::scenes {

/// An inclusive frame range.
using FrameRange = std::pair<int, int>;

/// The frames to run: the scene's range, or `override` when given.
FrameRange frame_range(const SceneDesc& scene, const std::optional<FrameRange>& override);

/// Opens the scene's input animation over `range`. Throws mstamp::Error naming the input
/// when frames of the range are missing.
core::Sequence open_input(const SceneDesc& scene, const FrameRange& range);

/// Clusters one layer over the whole sequence (selection by the layer's rule or score
/// script). Errors name the scene location of the rule or the script's line.
core::Tracks cluster_layer(const LayerDesc& layer, core::Sequence& input, const std::string& labels_dir = "",
                           core::ClusterSummary* summary = nullptr);

/// A layer's brushes, loaded, and the catalog the shader reads them through.
struct LayerBrushes {
    std::vector<std::unique_ptr<stamps::Brush>> brushes;  ///< in the layer's order
    stamps::InMemoryBrushCatalog catalog;
};

/// Loads every brush of a layer; errors say which brush ("while loading brush "fish" (...)").
std::unique_ptr<LayerBrushes> load_brushes(const LayerDesc& layer);

/// Runs every layer's shader over its tracks (`tracks[i]` belongs to `scene.layers[i]`) and
/// returns the stamps of every frame. Deterministic for any thread count; any shader error
/// throws before anything is returned. `warnings`, when given, receives a line for each
/// shader parameter a layer's shader never read over all its clusters
/// ("scene.json:/layers/0/shader/params/speed: the shader never reads params.speed").
stamps::StampSet shade_layers(const SceneDesc& scene, const std::vector<core::Tracks>& tracks,
                              const std::vector<std::unique_ptr<LayerBrushes>>& brushes,
                              std::vector<std::string>* warnings = nullptr);

/// The tracks file of layer `index` for an output named `out`: `out` itself for a one-layer
/// scene, else `out` with the layer name before the extension (tracks.fish.json).
std::string layer_tracks_path(const std::string& out, const SceneDesc& scene, size_t index);

}  // namespace mstamp::scenes
