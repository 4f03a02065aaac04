// Scene validation and assembly, and surface reconstruction at ray hits.
#include "render/scene.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat4x4.hpp>

#include "core/error.h"
#include "render/embree_device.h"
#include "render/microfacet.h"

namespace mstamp::render {

namespace {

// m·v and m·(p, 1), written out so that they inline (glm's operator* stays a call here).
vec3 mul(const glm::mat3& m, const vec3& v) { return m[0] * v.x + m[1] * v.y + m[2] * v.z; }
vec3 transform_point(const glm::mat4& m, const vec3& p) {
    return vec3(m[0]) * p.x + vec3(m[1]) * p.y + vec3(m[2]) * p.z + vec3(m[3]);
}

// Appends the emitting triangles of `m`: corners in the world through `to_world`, or kept in
// the prototype's space for an instance that moves (`motion` >= 0 names its transforms);
// normal and area always in the world at shutter open, the emitting side where the vertex
// normals point (a mirroring transform keeps it).
void add_emitters(const MeshDesc& m, const Material* material, const glm::mat4& to_world, int motion, float opacity,
                  std::vector<EmissiveTriangle>& out) {
    const bool keep_object_space = motion >= 0;
    const bool mirrored = glm::determinant(glm::mat3(to_world)) < 0;
    for (const glm::uvec3& t : m.triangles) {
        EmissiveTriangle e;
        const vec3 q0 = m.positions[t.x], q1 = m.positions[t.y], q2 = m.positions[t.z];
        const vec3 w0 = transform_point(to_world, q0), w1 = transform_point(to_world, q1),
                   w2 = transform_point(to_world, q2);
        auto corner = [&](const std::vector<vec3>& v, uint32_t k) {
            return keep_object_space ? v[k] : transform_point(to_world, v[k]);
        };
        e.p0 = corner(m.positions, t.x);
        e.p1 = corner(m.positions, t.y);
        e.p2 = corner(m.positions, t.z);
        if (!m.positions_close.empty()) {
            e.deforms = true;
            e.c0 = corner(m.positions_close, t.x);
            e.c1 = corner(m.positions_close, t.y);
            e.c2 = corner(m.positions_close, t.z);
        }
        e.motion = motion;
        e.uv0 = m.uvs.empty() ? vec2(0.0f) : m.uvs[t.x];
        e.uv1 = m.uvs.empty() ? vec2(0.0f) : m.uvs[t.y];
        e.uv2 = m.uvs.empty() ? vec2(0.0f) : m.uvs[t.z];
        const bool against_normals =
            !m.normals.empty() && glm::dot(glm::cross(q1 - q0, q2 - q0), m.normals[t.x] + m.normals[t.y] + m.normals[t.z]) < 0;
        e.side = against_normals != mirrored ? -1.0f : 1.0f;
        const vec3 c = glm::cross(w1 - w0, w2 - w0);
        e.area = 0.5f * glm::length(c);
        e.normal = e.area > 0 ? e.side * c / (2.0f * e.area) : vec3(0, 0, 1);
        e.opacity = opacity;
        e.material = material;
        out.push_back(e);
    }
}

std::string named(const std::string& kind, size_t i, const std::string& name) {
    return kind + "/" + std::to_string(i) + (name.empty() ? "" : " (" + name + ")");
}

}  // namespace

Scene::Scene(SceneDesc desc, std::vector<std::shared_ptr<const Prototype>> shared)
    : m_desc(std::move(desc)), m_textures(m_desc.texture_decoder) {
    const RenderSettings& rs = m_desc.settings;
    if (rs.width <= 0 || rs.height <= 0)
        throw Error("render/resolution", "must be positive, got " + std::to_string(rs.width) + "x" +
                                             std::to_string(rs.height));
    if (rs.samples <= 0) throw Error("render/samples", "must be >= 1, got " + std::to_string(rs.samples));
    if (rs.max_depth < 1) throw Error("render/max_depth", "must be >= 1, got " + std::to_string(rs.max_depth));
    if (rs.rr_depth < 1) throw Error("render/rr_depth", "must be >= 1");
    if (rs.tile_size < 1) throw Error("render/tile_size", "must be >= 1");
    if (!(rs.clamp >= 0)) throw Error("render/clamp", "must be >= 0 (0 is off)");
    if (!(rs.noise_target >= 0) || !std::isfinite(rs.noise_target))
        throw Error("render/noise_target", "must be a finite number >= 0 (0 is off)");
    if (rs.min_samples < 0) throw Error("render/min_samples", "must be >= 0 (0 is the default)");
    m_camera = std::make_unique<Camera>(m_desc.camera, rs.width, rs.height, "camera");

    for (size_t i = 0; i < m_desc.materials.size(); ++i) {
        m_materials.push_back(std::make_shared<const Material>(m_desc.materials[i], m_textures,
                                                         named("materials", i, m_desc.materials[i].name)));
        if (m_materials.back()->has_transparency()) m_has_transparency = true;
        if (rs.transparent_shadows && m_materials.back()->is_dielectric()) m_has_transparency = true;
    }

    // World geometry, emissive triangles become area lights.
    GeometryList world;
    std::vector<EmissiveTriangle> emitters;
    std::vector<std::pair<TrsTransform, TrsTransform>> emitter_motions;
    for (size_t i = 0; i < m_desc.meshes.size(); ++i) {
        const MeshDesc& m = m_desc.meshes[i];
        validate_mesh(m, m_materials.size(), named("meshes", i, m.name));
        GeometryRecord rec;
        rec.mesh = &m;
        rec.material = m_materials[size_t(m.material)].get();
        if (rec.material->is_emissive()) {
            rec.light_offset = uint32_t(emitters.size());
            add_emitters(m, rec.material, glm::mat4(1.0f), -1, 1.0f, emitters);
        }
        m_world.push_back(rec);
        world.meshes.push_back(&m);
    }
    for (size_t i = 0; i < m_desc.spheres.size(); ++i) {
        const SphereSetDesc& s = m_desc.spheres[i];
        validate_spheres(s, m_materials.size(), named("spheres", i, s.name));
        GeometryRecord rec;
        rec.spheres = &s;
        rec.material = m_materials[size_t(s.material)].get();
        if (rec.material->is_emissive()) m_lights_cover_emitters = false;  // spheres are not light-sampled
        m_world.push_back(rec);
        world.spheres.push_back(&s);
    }
    // m_world now holds meshes, then spheres: the order of Embree geometry ids.

    for (size_t p = 0; p < m_desc.prototypes.size(); ++p)
        m_prototypes.push_back(std::make_shared<const Prototype>(m_desc.prototypes[p], m_materials,
                                                                 named("prototypes", p, m_desc.prototypes[p].name)));
    for (std::shared_ptr<const Prototype>& p : shared) {
        MSTAMP_CHECK(p != nullptr);
        m_prototypes.push_back(std::move(p));
    }
    std::vector<const EmbreePrototype*> prototypes;
    for (const std::shared_ptr<const Prototype>& p : m_prototypes) {
        prototypes.push_back(&p->rays());
        if (p->has_transparency()) m_has_transparency = true;
        if (p->has_motion_blur()) m_has_motion_blur = true;
    }
    for (const MeshDesc& m : m_desc.meshes)
        if (!m.positions_close.empty()) m_has_motion_blur = true;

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
        if (!is_finite(inst.tint) || min_component(inst.tint) < 0)
            throw Error(where, "tint must be finite and >= 0");
        if (!(inst.opacity >= 0 && inst.opacity <= 1)) throw Error(where, "opacity must be in [0, 1]");
        if (inst.opacity < 1) m_has_transparency = true;
        TrsTransform open, close;
        if (inst.has_motion_blur) {
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r)
                    if (!std::isfinite(inst.transform_close[c][r]))
                        throw Error(where, "shutter-close transform is not finite");
            open = decompose_trs(inst.transform, where);
            close = same_hemisphere(open, decompose_trs(inst.transform_close, where + " (shutter close)"));
            m_has_motion_blur = true;
        }
        const glm::mat4 to_object = glm::inverse(inst.transform);
        auto abs3 = [](const glm::mat4& m) {
            glm::mat3 a(m);
            for (int c = 0; c < 3; ++c) a[c] = glm::abs(a[c]);
            return a;
        };
        const float g3 = float_error_gamma(3);
        const glm::mat3 abs_linear = abs3(inst.transform);
        InstanceRecord rec{m_prototypes[size_t(inst.prototype)].get(),
                           inst.transform,
                           to_object,
                           glm::inverseTranspose(linear),
                           abs_linear,
                           abs_linear * abs3(to_object),
                           g3 * glm::abs(vec3(inst.transform[3])) +
                               (2.0f * g3) * (abs_linear * glm::abs(vec3(to_object[3]))),
                           inst.stamp_id,
                           inst.cluster_id,
                           inst.brush_id,
                           inst.tint,
                           inst.opacity,
                           inst.has_motion_blur,
                           open,
                           close};
        // Its emissive meshes join the area lights (at the ray's time when it moves).
        const Prototype& proto = *rec.prototype;
        for (uint32_t g = 0; g < proto.desc().meshes.size(); ++g) {
            const Material* material = proto.material(g);
            if (!material->is_emissive()) continue;
            if (rec.light_offset == kNoId) {
                rec.light_offset = uint32_t(emitters.size());
                if (inst.has_motion_blur) emitter_motions.emplace_back(open, close);
            }
            const int motion = inst.has_motion_blur ? int(emitter_motions.size()) - 1 : -1;
            add_emitters(proto.desc().meshes[g], material, inst.transform, motion, inst.opacity, emitters);
        }
        m_instances.push_back(rec);
    }

    for (size_t i = 0; i < m_desc.suns.size(); ++i) m_suns.emplace_back(m_desc.suns[i], "suns/" + std::to_string(i));
    m_environment = std::make_unique<EnvironmentLight>(m_desc.environment, "environment");
    m_area_lights = std::make_unique<AreaLights>(std::move(emitters), std::move(emitter_motions));
    m_light_count = int(m_suns.size()) + (m_area_lights->is_empty() ? 0 : 1) + (m_environment->is_black() ? 0 : 1);
    m_light_point_is_used = !m_area_lights->is_empty() || !m_environment->is_black() ||
                            std::any_of(m_suns.begin(), m_suns.end(), [](const SunLight& s) { return !s.is_delta(); });

    m_rays = std::make_unique<EmbreeScene>(shared_embree_device(), world, prototypes, m_desc.instances);
}

Scene::~Scene() = default;

// The bound of a point on an instance, in the world: its object-space bound carried through
// the transform (pbrt-v3's bound for an affine transform), plus the error Embree makes taking
// the next ray's origin back into the prototype's space with its own float inverse (so
// counted twice), carried out again:
//   |M|·((γ₃+1)·e + γ₃·|p|) + γ₃·|T|  +  2γ₃·(|M|·|M⁻¹|·|p_world| + |M|·|T⁻¹|).
vec3 Scene::instance_point_error(const InstanceRecord& inst, const vec3& p_object, const vec3& error_object,
                                 const vec3& p_world) {
    const float g3 = float_error_gamma(3);
    return mul(inst.abs_linear, (g3 + 1.0f) * error_object + g3 * glm::abs(p_object)) + inst.abs_translation_error +
           (2.0f * g3) * mul(inst.abs_round_trip, glm::abs(p_world));
}

bool Scene::intersect(const Ray& ray, SurfacePoint& sp) const {
    RayHit hit;
    if (!m_rays->intersect(ray, hit)) return false;
    fill(hit, ray, sp);
    return true;
}

void Scene::fill(const RayHit& hit, const Ray& ray, SurfacePoint& sp) const {
    const InstanceRecord* inst = hit.instance == kNoId ? nullptr : &m_instances[hit.instance];
    GeometryRecord rec;
    if (inst) {
        rec.mesh = inst->prototype->mesh(hit.geometry);
        rec.spheres = inst->prototype->spheres(hit.geometry);
        rec.material = inst->prototype->material(hit.geometry);
    } else {
        rec = m_world[hit.geometry];
    }
    sp.t = hit.t;
    sp.material = rec.material;
    sp.stamp_id = inst ? inst->stamp_id : -1;
    sp.cluster_id = inst ? inst->cluster_id : -1;
    sp.brush_id = inst ? inst->brush_id : -1;
    sp.tint = inst ? inst->tint : vec3(1.0f);
    sp.opacity = inst ? inst->opacity : 1.0f;
    sp.light_index = kNoId;
    vec3 ng, ns;
    vec3 on_surface, on_surface_error;  // the hit rebuilt on the surface, in object space
    if (rec.mesh) {
        const MeshDesc& m = *rec.mesh;
        const glm::uvec3 tri = m.triangles[hit.primitive];
        const float b1 = hit.uv.x, b2 = hit.uv.y, b0 = 1.0f - b1 - b2;
        // Embree's Ng is cross(p1 - p0, p2 - p0) (counter-clockwise front), in object space.
        ng = hit.ng;
        ns = m.normals.empty() ? ng : b0 * m.normals[tri.x] + b1 * m.normals[tri.y] + b2 * m.normals[tri.z];
        // The point rebuilt from the barycentrics lies on the triangle to within its rounding
        // (pbrt-v4's bound), however far the ray travelled; a moving mesh's corners are
        // interpolated to the ray's time as Embree does.
        vec3 q[3], q_error(0.0f);
        for (int k = 0; k < 3; ++k) {
            q[k] = m.positions[tri[k]];
            if (!m.positions_close.empty()) {
                const vec3 close = m.positions_close[tri[k]];
                q_error += float_error_gamma(3) * (glm::abs(q[k]) + glm::abs(close));
                q[k] = (1.0f - ray.time) * q[k] + ray.time * close;
            }
        }
        on_surface = b0 * q[0] + b1 * q[1] + b2 * q[2];
        on_surface_error =
            float_error_gamma(7) * (glm::abs(b0 * q[0]) + glm::abs(b1 * q[1]) + glm::abs(b2 * q[2])) + q_error;
        sp.uv = m.uvs.empty() ? vec2(b1, b2) : b0 * m.uvs[tri.x] + b1 * m.uvs[tri.y] + b2 * m.uvs[tri.z];
        if (rec.light_offset != kNoId) sp.light_index = rec.light_offset + hit.primitive;
        if (inst && inst->light_offset != kNoId) {
            const uint32_t first = inst->prototype->first_emitter(hit.geometry);
            if (first != kNoId) sp.light_index = inst->light_offset + first + hit.primitive;
        }
    } else {
        const SphereSetDesc& s = *rec.spheres;
        const vec3 p_world = ray.origin + hit.t * ray.direction;
        vec3 p_object = p_world;
        if (inst && inst->has_motion_blur)
            p_object = vec3(glm::inverse(interpolate_trs(inst->open, inst->close, ray.time)) * glm::vec4(p_world, 1.0f));
        else if (inst)
            p_object = vec3(inst->to_object * glm::vec4(p_world, 1.0f));
        const vec3 c = s.centers[hit.primitive];
        const vec3 d = glm::normalize(p_object - c);
        ng = ns = d;
        sp.uv = EnvironmentLight::direction_to_uv(d);
        // Projected back onto the sphere: its error no longer depends on the ray's length.
        const float radius = s.radii[hit.primitive];
        on_surface = c + radius * d;
        on_surface_error = float_error_gamma(6) * (glm::abs(c) + glm::abs(radius * d));
    }
    // In the world. An instance's moving transform is Embree's own: its hits keep the
    // parametric point, with the rounding in o + t·d and in the t Embree found.
    if (!inst) {
        sp.p = on_surface;
        sp.error = on_surface_error;
    } else if (!inst->has_motion_blur) {
        sp.p = transform_point(inst->to_world, on_surface);
        sp.error = instance_point_error(*inst, on_surface, on_surface_error, sp.p);
    } else {
        sp.p = ray.origin + hit.t * ray.direction;
        sp.error = float_error_gamma(32) * (glm::abs(ray.origin) + glm::abs(hit.t * ray.direction));
    }
    if (inst && inst->has_motion_blur) {
        const glm::mat3 to_world = glm::inverseTranspose(glm::mat3(interpolate_trs(inst->open, inst->close, ray.time)));
        ng = to_world * ng;
        ns = to_world * ns;
    } else if (inst) {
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

vec3 Scene::transmittance(const Ray& ray, const MediumStack& media, bool* through_dielectric) const {
    if (through_dielectric) *through_dielectric = false;
    const Material* inner = media.inner();
    if (!m_has_transparency && !(inner && inner->has_absorption()))
        return vec3(m_rays->occluded(ray) ? 0.0f : 1.0f);
    const bool through_dielectrics = m_desc.settings.transparent_shadows;
    const float speed = glm::length(ray.direction);  // world length per unit of t
    const vec3 dir = ray.direction / speed;
    MediumStack inside = media;
    Ray r = ray;
    vec3 t(1.0f);
    for (int crossings = 0; crossings < 64; ++crossings) {
        SurfacePoint sp;
        if (!intersect(r, sp)) return t * inside.attenuation((r.tmax - r.tmin) * speed);
        t *= inside.attenuation(sp.t * speed);
        const Material& m = *sp.material;
        if (through_dielectrics && m.is_dielectric()) {
            // Cosine to the outward normal: positive entering through the front face.
            const float cos_i = -glm::dot(dir, sp.ng);
            t *= 1.0f - fresnel_dielectric(cos_i, m.ior());
            if (through_dielectric) *through_dielectric = true;
            if (cos_i > 0) inside.enter(&m);
            else inside.leave(&m);
        } else {
            const float op = m.opacity(sp.uv) * sp.opacity;
            if (op >= 1) return vec3(0.0f);
            t *= 1.0f - op;
        }
        if (max_component(t) <= 0) return vec3(0.0f);
        // Continue past the hit, from just beyond it, for what is left of the segment.
        r.origin = offset_ray_origin(sp.p, sp.error, sp.ng, r.direction);
        r.tmin = 0;
        r.tmax -= sp.t;
        if (r.tmax <= 0) return t;
    }
    return vec3(0.0f);
}

}  // namespace mstamp::render
