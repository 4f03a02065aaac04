// libFuzzer target: the glTF 2.0 / GLB loader and the poser (node TRS, skins, morph targets):
// an asset that loads is posed at rest and at a few times of every clip.
#include <memory>

#include "core/io/gltf_asset.h"
#include "core/io/gltf_pose.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mstamp;
    fuzz::expect_loaded_or_error([&] {
        // The first byte picks the name, so both the .gltf (JSON) and .glb paths are reached.
        const bool glb = size >= 4 && data[0] == 'g';
        const auto asset = std::make_shared<const core::GltfAsset>(
            core::parse_gltf(fuzz::bytes(data, size), glb ? "fuzz.glb" : "fuzz.gltf"));
        const core::GltfPoser poser(asset);
        poser.rest();
        for (size_t a = 0; a < asset->animations.size(); ++a)
            for (double t : {0.0, 0.3, 1e6}) poser.pose(int(a), t);
    });
    return 0;
}
