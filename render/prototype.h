// Geometry placed by instances: validated meshes and spheres with their materials and a
// committed Embree scene, shared by the scenes of any number of frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/embree_scene.h"
#include "render/material.h"
#include "render/scene_desc.h"

namespace mstamp::render {

/// Throws mstamp::Error at `where` for a material index outside [0, material_count), a
/// non-finite or huge position (Embree would drop its triangles), normal or uv channels of the
/// wrong length, a zero or non-finite normal, a non-finite uv, or a triangle index out of range.
void validate_mesh(const MeshDesc& mesh, size_t material_count, const std::string& where);
/// Throws mstamp::Error at `where` for a bad material index, radii not matching the centres, a
/// non-finite centre or a radius that is not finite and > 0.
void validate_spheres(const SphereSetDesc& spheres, size_t material_count, const std::string& where);

/// A prototype ready to be instanced. Geometry ids are the mesh indices followed by the sphere
/// set indices, as in EmbreeScene. Immutable after construction, so thread safe. The materials'
/// textures belong to a TextureCache that must outlive the prototype.
class Prototype {
public:
    /// Validates `desc` (its mesh and sphere `material` fields index `materials`) and builds its
    /// Embree scene. Errors name `where` ("prototypes/3 (fish)/meshes/0: vertex 2 ...").
    Prototype(PrototypeDesc desc, std::vector<std::shared_ptr<const Material>> materials, const std::string& where);
    ~Prototype();
    Prototype(const Prototype&) = delete;
    Prototype& operator=(const Prototype&) = delete;

    const PrototypeDesc& desc() const { return m_desc; }
    size_t geometry_count() const { return m_desc.meshes.size() + m_desc.spheres.size(); }
    /// The mesh of geometry `geometry`, or nullptr when it is a sphere set.
    const MeshDesc* mesh(uint32_t geometry) const {
        return geometry < m_desc.meshes.size() ? &m_desc.meshes[geometry] : nullptr;
    }
    /// The sphere set of geometry `geometry`, or nullptr when it is a mesh.
    const SphereSetDesc* spheres(uint32_t geometry) const {
        return geometry < m_desc.meshes.size() ? nullptr : &m_desc.spheres[geometry - m_desc.meshes.size()];
    }
    const Material* material(uint32_t geometry) const { return m_geometry_materials[geometry]; }
    /// Where mesh `geometry`'s triangles start among the prototype's emissive triangles (its
    /// emissive meshes' triangles in mesh order), or kNoId when it does not emit.
    uint32_t first_emitter(uint32_t geometry) const {
        return geometry < m_first_emitter.size() ? m_first_emitter[geometry] : kNoId;
    }
    bool has_transparency() const { return m_has_transparency; }
    /// True when a mesh moves over the shutter (has positions_close).
    bool has_motion_blur() const { return m_has_motion_blur; }
    const EmbreePrototype& rays() const { return *m_rays; }
    /// Bytes held by the geometry arrays plus an estimate of Embree's BVH (what a cache charges).
    size_t memory_bytes() const { return m_bytes; }

private:
    PrototypeDesc m_desc;
    std::vector<std::shared_ptr<const Material>> m_materials;
    std::vector<const Material*> m_geometry_materials;
    std::vector<uint32_t> m_first_emitter;  // per mesh
    std::unique_ptr<EmbreePrototype> m_rays;
    size_t m_bytes = 0;
    bool m_has_transparency = false;
    bool m_has_motion_blur = false;
};

}  // namespace mstamp::render
