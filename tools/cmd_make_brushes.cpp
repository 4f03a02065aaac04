// mstamp make-brushes: writes the shipped glTF brushes (fish, butterfly, bird) and the dancer body from code.
#include <cstdio>

#include "core/atomic_file.h"
#include "core/io/gltf_asset.h"
#include "tools/brush_models.h"
#include "tools/commands.h"

namespace mstamp::tools {

const char* const kMakeBrushesHelp =
    "usage: mstamp make-brushes --out DIR\n\n"
    "Writes the shipped brushes fish.glb, butterfly.glb and bird.glb (binary glTF 2.0 with\n"
    "skinning or node animation, named clips, a PBR material and a small PNG texture each,\n"
    "rest radius 1) and the dancer body dancer.glb (life size, clip 'dance') into DIR. The output is byte-for-byte reproducible; the copies in\n"
    "scenes/brushes/ were made with: mstamp make-brushes --out scenes/brushes\n";

int run_make_brushes(Args& args) {
    const std::string out = args.require("out");
    args.finish(0);
    core::make_directories(out);
    for (const ShippedBrush& b : shipped_brushes()) {
        const std::string path = out + "/" + b.file;
        const core::GltfAsset asset = b.make();
        const std::string bytes = core::encode_glb(asset);
        core::write_file_atomically(
            path, [&](std::ostream& os) { os.write(bytes.data(), std::streamsize(bytes.size())); });
        std::printf("wrote %s (%zu bytes; clips: %s)\n", path.c_str(), bytes.size(),
                    asset.clip_list().c_str());
    }
    return 0;
}

}  // namespace mstamp::tools
