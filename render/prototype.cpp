// Prototype validation and construction.
#include "render/prototype.h"

#include <cstdio>

#include "core/error.h"
#include "render/embree_device.h"

namespace mstamp::render {

namespace {

std::string vec_str(const glm::vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
    return buf;
}

std::string named(const std::string& kind, size_t i, const std::string& name) {
    return kind + "/" + std::to_string(i) + (name.empty() ? "" : " (" + name + ")");
}

// Embree's BVH over triangles and spheres costs about this much per primitive (BVH4 nodes plus
// the leaf copies of the vertices); an estimate for the cache budget, not a measurement.
constexpr size_t kBvhBytesPerPrimitive = 64;

}  // namespace

void validate_mesh(const MeshDesc& m, size_t material_count, const std::string& where) {
    const size_t n = m.positions.size();
    if (m.material < 0 || size_t(m.material) >= material_count)
        throw Error(where, "material " + std::to_string(m.material) + " does not exist (" +
                               std::to_string(material_count) + " materials)");
    for (size_t i = 0; i < n; ++i)
        if (!is_finite(m.positions[i]) || std::abs(max_component(glm::abs(m.positions[i]))) > 1e18f)
            throw Error(where, "vertex " + std::to_string(i) + " position " + vec_str(m.positions[i]) +
                                   " is not finite (Embree would drop its triangles)");
    if (!m.positions_close.empty() && m.positions_close.size() != n)
        throw Error(where, std::to_string(m.positions_close.size()) + " shutter-close positions for " +
                               std::to_string(n) + " vertices");
    for (size_t i = 0; i < m.positions_close.size(); ++i)
        if (!is_finite(m.positions_close[i]) || std::abs(max_component(glm::abs(m.positions_close[i]))) > 1e18f)
            throw Error(where, "vertex " + std::to_string(i) + " shutter-close position " +
                                   vec_str(m.positions_close[i]) + " is not finite");
    if (!m.normals.empty() && m.normals.size() != n)
        throw Error(where, std::to_string(m.normals.size()) + " normals for " + std::to_string(n) + " vertices");
    if (!m.uvs.empty() && m.uvs.size() != n)
        throw Error(where, std::to_string(m.uvs.size()) + " uvs for " + std::to_string(n) + " vertices");
    for (size_t i = 0; i < m.normals.size(); ++i)
        if (!is_finite(m.normals[i]) || glm::length(m.normals[i]) == 0)
            throw Error(where, "vertex " + std::to_string(i) + " normal " + vec_str(m.normals[i]) +
                                   " is not a finite non-zero vector");
    for (size_t i = 0; i < m.uvs.size(); ++i)
        if (!std::isfinite(m.uvs[i].x) || !std::isfinite(m.uvs[i].y))
            throw Error(where, "vertex " + std::to_string(i) + " uv is not finite");
    for (size_t t = 0; t < m.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k)
            if (m.triangles[t][k] >= n)
                throw Error(where, "triangle " + std::to_string(t) + " uses vertex " +
                                       std::to_string(m.triangles[t][k]) + " of " + std::to_string(n));
}

void validate_spheres(const SphereSetDesc& s, size_t material_count, const std::string& where) {
    if (s.material < 0 || size_t(s.material) >= material_count)
        throw Error(where, "material " + std::to_string(s.material) + " does not exist");
    if (s.radii.size() != s.centers.size())
        throw Error(where, std::to_string(s.radii.size()) + " radii for " + std::to_string(s.centers.size()) +
                               " centres");
    for (size_t i = 0; i < s.centers.size(); ++i) {
        if (!is_finite(s.centers[i]))
            throw Error(where, "sphere " + std::to_string(i) + " centre " + vec_str(s.centers[i]) + " is not finite");
        if (!std::isfinite(s.radii[i]) || s.radii[i] <= 0)
            throw Error(where, "sphere " + std::to_string(i) + " radius must be finite and > 0");
    }
}

Prototype::Prototype(PrototypeDesc desc, std::vector<std::shared_ptr<const Material>> materials,
                     const std::string& where)
    : m_desc(std::move(desc)), m_materials(std::move(materials)) {
    GeometryList list;
    for (size_t i = 0; i < m_desc.meshes.size(); ++i) {
        const MeshDesc& m = m_desc.meshes[i];
        validate_mesh(m, m_materials.size(), where + "/" + named("meshes", i, m.name));
        m_geometry_materials.push_back(m_materials[size_t(m.material)].get());
        list.meshes.push_back(&m);
        m_bytes += m.positions.size() * sizeof(glm::vec3) + m.normals.size() * sizeof(glm::vec3) +
                   m.uvs.size() * sizeof(glm::vec2) + m.triangles.size() * (sizeof(glm::uvec3) + kBvhBytesPerPrimitive);
    }
    for (size_t i = 0; i < m_desc.spheres.size(); ++i) {
        const SphereSetDesc& s = m_desc.spheres[i];
        validate_spheres(s, m_materials.size(), where + "/" + named("spheres", i, s.name));
        m_geometry_materials.push_back(m_materials[size_t(s.material)].get());
        list.spheres.push_back(&s);
        m_bytes += s.centers.size() * (sizeof(glm::vec3) + sizeof(float) + kBvhBytesPerPrimitive);
    }
    uint32_t emitters = 0;
    for (size_t i = 0; i < m_desc.meshes.size(); ++i) {
        const bool emits = m_geometry_materials[i]->is_emissive();
        m_first_emitter.push_back(emits ? emitters : kNoId);
        if (emits) emitters += uint32_t(m_desc.meshes[i].triangles.size());
    }
    for (const MeshDesc& m : m_desc.meshes)
        if (!m.positions_close.empty()) m_has_motion_blur = true;
    for (const Material* m : m_geometry_materials)
        if (m->has_transparency()) m_has_transparency = true;
    m_rays = std::make_unique<EmbreePrototype>(shared_embree_device(), list, where);
}

Prototype::~Prototype() = default;

}  // namespace mstamp::render
