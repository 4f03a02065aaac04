// Exporting a shot's stamps to other DCCs: one animated glTF scene, or per-frame baked geometry.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/frame.h"
#include "core/io/gltf_asset.h"
#include "core/io/gltf_scene_writer.h"
#include "scenes/pipeline.h"
#include "scenes/shot.h"
#include "stamps/stamp.h"

namespace mstamp::scenes {

/// Which stamps an export takes: an inclusive frame range and one layer (empty: every layer).
struct ExportSelection {
    FrameRange frames{0, 0};
    std::string layer;
};

/// One frame of stamps as geometry: every stamp the renderer draws on the frame (opacity > 0),
/// posed exactly as the renderer poses it (the same quantised pose key) and placed in world
/// space, meshes appended in the frame's stamp order. Per vertex: the stamp id, the brush index
/// (into ShotBrushes) and the cluster id.
struct BakedFrame {
    core::Frame geometry;  ///< positions, unit normals, triangles
    std::vector<int32_t> stamp_ids;
    std::vector<int32_t> brushes;
    std::vector<int32_t> clusters;
};

/// Bakes the stamps of `frame` (of layer `selection.layer` when not empty). Throws
/// mstamp::Error at `where` naming the stamp for an unknown brush, clip or parameter.
BakedFrame bake_frame(const stamps::StampSet& set, int frame, const ShotBrushes& brushes,
                      const std::string& layer, const std::string& where);

/// An animated glTF scene of the selected stamps and what glTF could not carry.
struct GltfExport {
    core::GltfAsset asset;
    core::GltfWriteExtras extras;
    size_t stamp_nodes = 0;        ///< one per (layer, stamp id, brush)
    size_t procedural_meshes = 0;  ///< distinct baked poses (procedural brushes, reshaped glTF)
    /// Stamps of glTF brushes baked pose by pose instead of skinned, because a shader deformed
    /// (bend, twist, stretch, taper), blended or re-weighted (morph) them on some frame.
    size_t reshaped_stamps = 0;
    /// One line listing what was not carried (partial opacity, tint), empty when nothing was lost.
    std::string warning;
};

/// Builds the glTF scene of the selection. Time 0 is the selection's first frame, one frame
/// every 1/fps seconds. Per stamp a root node `layer/stamp_id` keyed on every frame: translation
/// and rotation LINEAR, scale STEP and 0 on the frames where the stamp is absent or has opacity
/// 0. A glTF brush's default-scene nodes are copied under it (meshes, materials and images once
/// per brush, a skin per stamp), and the clip the stamp plays is baked per frame at the pose key
/// the renderer uses (node TRS and morph weights the brush's clips animate, LINEAR). A
/// procedural brush is baked: one mesh per distinct pose key over the selection, shared by the
/// stamps in that pose; a stamp has one child node per pose it takes, scale 1 (STEP) on the
/// frames it shows it. Stamp node extras: layer, stamp_id, cluster, brush, brush_index, and the
/// per-frame opacity and tint when they are not 1. Deterministic. Errors as bake_frame.
GltfExport export_gltf(const stamps::StampSet& set, const ShotBrushes& brushes,
                       const ExportSelection& selection, const std::string& where);

}  // namespace mstamp::scenes
