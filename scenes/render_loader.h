// Parsing a scene's `render` section (internal to the scene loader; brings in nlohmann/json).
#pragma once

#include <string>

#include "core/io/json_reader.h"
#include "scenes/render_desc.h"

namespace mstamp::scenes {

/// Reads `render` into a RenderDesc, recording every problem in the node's document.
/// `dir` resolves relative paths, `scene_stem` names the default output, `input_type` picks the
/// default base mode (mesh for meshes, surface for particles); `colliders_pattern` is the
/// frame pattern of the input simulation's moving colliders (empty without `input.simulate`).
RenderDesc parse_render(core::JsonNode node, const std::string& dir, const std::string& scene_stem,
                        const std::string& input_type, const std::string& colliders_pattern);

}  // namespace mstamp::scenes
