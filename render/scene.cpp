// Scene validation and assembly, and surface reconstruction at ray hits.
#include "render/scene.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat4x4.hpp>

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

}  // namespace

void Scene::validate_mesh(const MeshDesc& m, const std::string& where) const {
    const size_t n = m.positions.size();
    if (m.material < 0 || size_t(m.material) >= m_materials.size())
        throw Error(where, "material " + std::to_string(m.material) + " does not exist (" +
                               std::to_string(m_materials.size()) + " materials)");
    for (size_t i = 0; i < n; ++i)
        if (!is_finite(m.positions[i]) || std::abs(max_component(glm::abs(m.positions[i]))) > 1e18f)
            throw Error(where, "vertex " + std::to_string(i) + " position " + vec_str(m.positions[i]) +
                                   " is not finite (Embree would drop its triangles)");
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

void Scene::validate_spheres(const SphereSetDesc& s, const std::string& where) const {
    if (s.material < 0 || size_t(s.material) >= m_materials.size())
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

Scene::Scene(SceneDesc desc) : m_desc(std::move(desc)) {
    const RenderSettings& rs = m_desc.settings;
    if (rs.width <= 0 || rs.height <= 0)
        throw Error("render/resolution", "must be positive, got " + std::to_string(rs.width) + "x" +
                                             std::to_string(rs.height));
    if (rs.samples <= 0) throw Error("render/samples", "must be >= 1, got " + std::to_string(rs.samples));
    if (rs.max_depth < 1) throw Error("render/max_depth", "must be >= 1, got " + std::to_string(rs.max_depth));
    if (rs.rr_depth < 1) throw Error("render/rr_depth", "must be >= 1");
    if (rs.tile_size < 1) throw Error("render/tile_size", "must be >= 1");
    if (!(rs.clamp >= 0)) throw Error("render/clamp", "must be >= 0 (0 is off)");
    m_camera = std::make_unique<Camera>(m_desc.camera, rs.width, rs.height, "camera");

    for (size_t i = 0; i < m_desc.materials.size(); ++i) {
        m_materials.push_back(std::make_unique<Material>(m_desc.materials[i], m_textures,
                                                         named("materials", i, m_desc.materials[i].name)));
        if (m_materials.back()->has_transparency()) m_has_transparency = true;
    }

    // World geometry, emissive triangles become area lights.
    GeometryList world;
    std::vector<EmissiveTriangle> emitters;
    for (size_t i = 0; i < m_desc.meshes.size(); ++i) {
        const MeshDesc& m = m_desc.meshes[i];
        validate_mesh(m, named("meshes", i, m.name));
        GeometryRecord rec;
        rec.mesh = &m;
        rec.material = m_materials[size_t(m.material)].get();
        if (rec.material->is_emissive()) {
            rec.light_offset = uint32_t(emitters.size());
            for (const glm::uvec3& t : m.triangles) {
                EmissiveTriangle e;
                e.p0 = m.positions[t.x];
                e.p1 = m.positions[t.y];
                e.p2 = m.positions[t.z];
                e.uv0 = m.uvs.empty() ? vec2(0.0f) : m.uvs[t.x];
                e.uv1 = m.uvs.empty() ? vec2(0.0f) : m.uvs[t.y];
                e.uv2 = m.uvs.empty() ? vec2(0.0f) : m.uvs[t.z];
                const vec3 c = glm::cross(e.p1 - e.p0, e.p2 - e.p0);
                e.area = 0.5f * glm::length(c);
                e.normal = e.area > 0 ? c / (2.0f * e.area) : vec3(0, 0, 1);
                if (!m.normals.empty() && glm::dot(e.normal, m.normals[t.x] + m.normals[t.y] + m.normals[t.z]) < 0)
                    e.normal = -e.normal;
                e.material = rec.material;
                emitters.push_back(e);
            }
        }
        m_world.push_back(rec);
        world.meshes.push_back(&m);
    }
    for (size_t i = 0; i < m_desc.spheres.size(); ++i) {
        const SphereSetDesc& s = m_desc.spheres[i];
        validate_spheres(s, named("spheres", i, s.name));
        GeometryRecord rec;
        rec.spheres = &s;
        rec.material = m_materials[size_t(s.material)].get();
        m_world.push_back(rec);
        world.spheres.push_back(&s);
    }
    // m_world now holds meshes, then spheres: the order of Embree geometry ids.

    std::vector<GeometryList> prototypes(m_desc.prototypes.size());
    for (size_t p = 0; p < m_desc.prototypes.size(); ++p) {
        const PrototypeDesc& proto = m_desc.prototypes[p];
        const std::string where = named("prototypes", p, proto.name);
        std::vector<GeometryRecord> recs;
        for (size_t i = 0; i < proto.meshes.size(); ++i) {
            validate_mesh(proto.meshes[i], where + "/" + named("meshes", i, proto.meshes[i].name));
            GeometryRecord rec;
            rec.mesh = &proto.meshes[i];
            rec.material = m_materials[size_t(proto.meshes[i].material)].get();
            recs.push_back(rec);
            prototypes[p].meshes.push_back(&proto.meshes[i]);
        }
        for (size_t i = 0; i < proto.spheres.size(); ++i) {
            validate_spheres(proto.spheres[i], where + "/" + named("spheres", i, proto.spheres[i].name));
            GeometryRecord rec;
            rec.spheres = &proto.spheres[i];
            rec.material = m_materials[size_t(proto.spheres[i].material)].get();
            recs.push_back(rec);
            prototypes[p].spheres.push_back(&proto.spheres[i]);
        }
        m_prototypes.push_back(std::move(recs));
    }
    for (size_t i = 0; i < m_desc.instances.size(); ++i) {
        const InstanceDesc& inst = m_desc.instances[i];
        const std::string where = "instances/" + std::to_string(i);
        if (inst.prototype < 0 || size_t(inst.prototype) >= m_prototypes.size())
            throw Error(where, "prototype " + std::to_string(inst.prototype) + " does not exist");
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                if (!std::isfinite(inst.transform[c][r])) throw Error(where, "transform is not finite");
        const glm::mat3 linear(inst.transform);
        if (std::abs(glm::determinant(linear)) < 1e-20f) throw Error(where, "transform is singular");
        InstanceRecord rec{inst.prototype, inst.transform, glm::inverse(inst.transform),
                           glm::inverseTranspose(linear), inst.stamp_id, inst.cluster_id};
        m_instances.push_back(rec);
    }

    for (size_t i = 0; i < m_desc.suns.size(); ++i) m_suns.emplace_back(m_desc.suns[i], "suns/" + std::to_string(i));
    m_environment = std::make_unique<EnvironmentLight>(m_desc.environment, "environment");
    m_area_lights = std::make_unique<AreaLights>(std::move(emitters));
    m_light_count = int(m_suns.size()) + (m_area_lights->is_empty() ? 0 : 1) + (m_environment->is_black() ? 0 : 1);

    m_rays = std::make_unique<EmbreeScene>(shared_embree_device(), world, prototypes, m_desc.instances);
}

Scene::~Scene() = default;

bool Scene::intersect(const Ray& ray, SurfacePoint& sp) const {
    RayHit hit;
    if (!m_rays->intersect(ray, hit)) return false;
    fill(hit, ray, sp);
    return true;
}

void Scene::fill(const RayHit& hit, const Ray& ray, SurfacePoint& sp) const {
    const InstanceRecord* inst = hit.instance == kNoId ? nullptr : &m_instances[hit.instance];
    const GeometryRecord& rec = inst ? m_prototypes[size_t(inst->prototype)][hit.geometry] : m_world[hit.geometry];
    sp.t = hit.t;
    sp.p = ray.origin + hit.t * ray.direction;
    sp.material = rec.material;
    sp.stamp_id = inst ? inst->stamp_id : -1;
    sp.cluster_id = inst ? inst->cluster_id : -1;
    sp.light_index = kNoId;
    vec3 ng, ns;
    if (rec.mesh) {
        const MeshDesc& m = *rec.mesh;
        const glm::uvec3 tri = m.triangles[hit.primitive];
        const float b1 = hit.uv.x, b2 = hit.uv.y, b0 = 1.0f - b1 - b2;
        // Embree's Ng is cross(p1 - p0, p2 - p0) (counter-clockwise front), in object space.
        ng = hit.ng;
        ns = m.normals.empty() ? ng : b0 * m.normals[tri.x] + b1 * m.normals[tri.y] + b2 * m.normals[tri.z];
        sp.uv = m.uvs.empty() ? vec2(b1, b2) : b0 * m.uvs[tri.x] + b1 * m.uvs[tri.y] + b2 * m.uvs[tri.z];
        if (rec.light_offset != kNoId) sp.light_index = rec.light_offset + hit.primitive;
    } else {
        const SphereSetDesc& s = *rec.spheres;
        vec3 p_object = inst ? vec3(inst->to_object * glm::vec4(sp.p, 1.0f)) : sp.p;
        const vec3 d = glm::normalize(p_object - s.centers[hit.primitive]);
        ng = ns = d;
        sp.uv = EnvironmentLight::direction_to_uv(d);
    }
    if (inst) {
        ng = inst->normal_to_world * ng;
        ns = inst->normal_to_world * ns;
    }
    ng = glm::normalize(ng);
    ns = glm::normalize(ns);
    if (!is_finite(ng)) ng = ns;
    if (glm::dot(ng, ns) < 0) ng = -ng;
    sp.ng = ng;
    sp.ns = ns;
}

float Scene::transmittance(const Ray& ray) const {
    if (!m_has_transparency) return m_rays->occluded(ray) ? 0.0f : 1.0f;
    Ray r = ray;
    float t = 1;
    for (int crossings = 0; crossings < 64; ++crossings) {
        SurfacePoint sp;
        if (!intersect(r, sp)) return t;
        const float op = sp.material->opacity(sp.uv);
        if (op >= 1) return 0;
        t *= 1.0f - op;
        if (t <= 0) return 0;
        // Continue past the hit along the same segment.
        r.tmin = sp.t * (1.0f + 1e-5f) + 1e-6f;
        if (r.tmin >= r.tmax) return t;
    }
    return 0;
}

}  // namespace mstamp::render
