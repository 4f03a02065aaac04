// A brush's glTF materials as render materials, and posed brush meshes as prototypes.
#pragma once

#include <string>
#include <vector>

#include "core/mesh.h"
#include "render/scene_desc.h"
#include "render/texture.h"
#include "stamps/brush.h"

namespace mstamp::render {

/// The render materials of `brush`: for a glTF brush one per asset material, in the asset's
/// order (metallic-roughness: base colour × texture, metallic and roughness × the texture's B
/// and G, emission × texture; alpha as authored: OPAQUE ignores it, MASK cuts it at the
/// cutoff, BLEND keeps it), their images stored in `textures` under "ASSET#image/N"; then,
/// last, `fallback` for parts without a material (and for procedural brushes, which have
/// only it).
std::vector<MaterialDesc> brush_materials(const stamps::Brush& brush, TextureCache& textures,
                                          const MaterialDesc& fallback);

/// A prototype of a posed brush mesh: one MeshDesc per mesh part (its own vertices), whose
/// material is the part's material index, or `fallback_material` for parts without one (or
/// outside [0, fallback_material)). A mesh without parts is one part with the fallback.
PrototypeDesc brush_prototype(const core::Mesh& mesh, int fallback_material, const std::string& name);

}  // namespace mstamp::render
