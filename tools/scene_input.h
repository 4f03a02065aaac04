// A scene for a command: loading it with its warnings shown, and making its input exist
// (running its `input.simulate` block into the cache when needed).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/tracks.h"
#include "scenes/pipeline.h"
#include "scenes/scene_desc.h"
#include "stamps/stamps_io.h"

namespace mstamp::tools {

/// Loads and validates the scene with its `--set` overrides (scenes::load_scene) and prints
/// each of its warnings on stderr as one "warning: ..." line.
scenes::SceneDesc load_scene_with_warnings(const std::string& path,
                                           const std::vector<std::string>& overrides = {});

/// When the scene's input comes from a `simulate` block and a frame of `range` is missing
/// from its cache folder, runs the shipped simulation (with the block's scale) into the
/// cache, with a progress bar and a one-line summary on stderr. Does nothing otherwise.
/// A cache whose frames are all present is reused as it is, even if the config changed
/// since: delete the folder to simulate again.
void ensure_scene_input(const scenes::SceneDesc& scene, const scenes::FrameRange& range);

/// Every layer of `scene` clustered over the scene's whole range (a line per layer on stderr),
/// or read from `tracks_path` (tracks.LAYER.json for several layers).
std::vector<core::Tracks> layer_tracks(const scenes::SceneDesc& scene,
                                       const std::optional<std::string>& tracks_path);

/// Layer → brush → clips of `scene`: what stamps read from a file must name.
stamps::KnownBrushes known_brushes(
    const scenes::SceneDesc& scene,
    const std::vector<std::unique_ptr<scenes::LayerBrushes>>& brushes);

}  // namespace mstamp::tools
