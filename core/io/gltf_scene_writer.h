// Writing an assembled glTF scene (an exported shot) as .glb or .gltf, with node and scene extras.
#pragma once

#include <map>
#include <string>

#include "core/io/gltf_asset.h"

namespace mstamp::core {

/// What a GltfAsset does not hold but an exported scene carries: JSON objects (as text) written
/// as the `extras` of nodes (by node index) and of the scene.
struct GltfWriteExtras {
    std::map<int, std::string> node_extras_json;
    std::string scene_extras_json;  ///< merged with the asset's forward/up/pivot extras
};

/// Encodes `asset` as binary glTF (`binary`) or as glTF JSON with its one buffer inline as a
/// data URI. Sampler inputs and inverse bind matrices with identical bytes share one accessor,
/// so a shot of many instances of a brush keyed on the same frames stays small. The same input
/// always gives the same bytes. Throws mstamp::Error naming `asset.path` for an invalid asset.
std::string encode_gltf(const GltfAsset& asset, const GltfWriteExtras& extras, bool binary);

}  // namespace mstamp::core
