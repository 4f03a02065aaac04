// Embree scene construction (meshes, sphere points, instances) and ray queries.
#include "render/embree_scene.h"

#include <embree3/rtcore.h>

#include <cstring>

#include <glm/gtc/type_ptr.hpp>

#include "core/error.h"
#include "render/embree_device.h"
#include "render/motion.h"
#include "render/ray_log.h"

namespace mstamp::render {

namespace {

void add_geometries(EmbreeDevice& device, RTCScene scene, const GeometryList& list, const std::string& where) {
        RTCDevice dev = device.handle();
        unsigned id = 0;
        for (const MeshDesc* mesh : list.meshes) {
            RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
            const bool is_moving = !mesh->positions_close.empty();
            if (is_moving) {
                rtcSetGeometryTimeStepCount(g, 2);
                auto* v1 = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 1, RTC_FORMAT_FLOAT3,
                                                                       3 * sizeof(float), mesh->positions.size()));
                if (v1) std::memcpy(v1, mesh->positions_close.data(), mesh->positions_close.size() * sizeof(glm::vec3));
            }
            auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                  3 * sizeof(float), mesh->positions.size()));
            auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                     3 * sizeof(unsigned), mesh->triangles.size()));
            if (v && t) {
                std::memcpy(v, mesh->positions.data(), mesh->positions.size() * sizeof(glm::vec3));
                std::memcpy(t, mesh->triangles.data(), mesh->triangles.size() * sizeof(glm::uvec3));
            }
            rtcCommitGeometry(g);
            rtcAttachGeometryByID(scene, g, id++);
            rtcReleaseGeometry(g);
            device.check(where + "mesh '" + mesh->name + "'");
        }
        for (const SphereSetDesc* spheres : list.spheres) {
            RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_SPHERE_POINT);
            auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                                  4 * sizeof(float), spheres->centers.size()));
            if (v)
                for (size_t i = 0; i < spheres->centers.size(); ++i) {
                    v[4 * i + 0] = spheres->centers[i].x;
                    v[4 * i + 1] = spheres->centers[i].y;
                    v[4 * i + 2] = spheres->centers[i].z;
                    v[4 * i + 3] = spheres->radii[i];
                }
            rtcCommitGeometry(g);
            rtcAttachGeometryByID(scene, g, id++);
            rtcReleaseGeometry(g);
            device.check(where + "spheres '" + spheres->name + "'");
        }
}

}  // namespace

struct EmbreePrototype::Impl {
    std::shared_ptr<EmbreeDevice> device;
    RTCScene scene = nullptr;
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
    }
};

EmbreePrototype::EmbreePrototype(std::shared_ptr<EmbreeDevice> device, const GeometryList& list,
                                 const std::string& where)
    : m_impl(std::make_unique<Impl>()) {
    m_impl->device = std::move(device);
    m_impl->scene = rtcNewScene(m_impl->device->handle());
    rtcSetSceneBuildQuality(m_impl->scene, RTC_BUILD_QUALITY_HIGH);
    add_geometries(*m_impl->device, m_impl->scene, list, where + ", ");
    rtcCommitScene(m_impl->scene);
    m_impl->device->check(where);
}

EmbreePrototype::~EmbreePrototype() = default;

struct EmbreeScene::Impl {
    std::shared_ptr<EmbreeDevice> device;
    RTCScene top = nullptr;
    uint32_t first_instance = 0;  // geometry id of instance 0: world geometries come first
    ~Impl() {
        if (top) rtcReleaseScene(top);
    }
};

EmbreeScene::EmbreeScene(std::shared_ptr<EmbreeDevice> device, const GeometryList& world,
                         const std::vector<const EmbreePrototype*>& prototypes, const std::vector<InstanceDesc>& instances)
    : m_impl(std::make_unique<Impl>()) {
    m_impl->device = std::move(device);
    RTCDevice dev = m_impl->device->handle();
    m_impl->top = rtcNewScene(dev);
    const bool has_instances = !instances.empty();
    rtcSetSceneBuildQuality(m_impl->top, has_instances ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM);
    if (has_instances) rtcSetSceneFlags(m_impl->top, RTC_SCENE_FLAG_DYNAMIC);
    add_geometries(*m_impl->device, m_impl->top, world, "");
    unsigned id = unsigned(world.meshes.size() + world.spheres.size());
    m_impl->first_instance = id;
    for (size_t i = 0; i < instances.size(); ++i) {
        const InstanceDesc& inst = instances[i];
        RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(g, prototypes[size_t(inst.prototype)]->m_impl->scene);
        if (inst.has_motion_blur) {
            // Shutter open and close as quaternion decompositions: Embree slerps the rotation.
            const std::string where = "instance " + std::to_string(i);
            const TrsTransform open = decompose_trs(inst.transform, where);
            const TrsTransform close = same_hemisphere(open, decompose_trs(inst.transform_close, where));
            rtcSetGeometryTimeStepCount(g, 2);
            unsigned step = 0;
            for (const TrsTransform* t : {&open, &close}) {
                RTCQuaternionDecomposition qd;
                rtcInitQuaternionDecomposition(&qd);
                rtcQuaternionDecompositionSetScale(&qd, t->scale.x, t->scale.y, t->scale.z);
                rtcQuaternionDecompositionSetQuaternion(&qd, t->rotation.w, t->rotation.x, t->rotation.y, t->rotation.z);
                rtcQuaternionDecompositionSetTranslation(&qd, t->translation.x, t->translation.y, t->translation.z);
                rtcSetGeometryTransformQuaternion(g, step++, &qd);
            }
        } else {
            rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, glm::value_ptr(inst.transform));
        }
        rtcCommitGeometry(g);
        rtcAttachGeometryByID(m_impl->top, g, id++);
        rtcReleaseGeometry(g);
        m_impl->device->check("instance " + std::to_string(i));
    }
    rtcCommitScene(m_impl->top);
    m_impl->device->check("scene commit");
}

EmbreeScene::~EmbreeScene() = default;

namespace {

void to_embree(const Ray& r, RTCRay& e) {
    e.org_x = r.origin.x;
    e.org_y = r.origin.y;
    e.org_z = r.origin.z;
    e.dir_x = r.direction.x;
    e.dir_y = r.direction.y;
    e.dir_z = r.direction.z;
    e.tnear = r.tmin;
    e.tfar = r.tmax;
    e.time = r.time;
    e.mask = 0xffffffffu;
    e.id = 0;
    e.flags = 0;
}

// Embree's instance geometry id → index of the InstanceDesc (ids after the world geometries).
uint32_t instance_index(uint32_t inst, uint32_t first_instance) {
    return inst == RTC_INVALID_GEOMETRY_ID ? kNoId : inst - first_instance;
}

}  // namespace

bool EmbreeScene::intersect(const Ray& ray, RayHit& hit) const {
    if (m_log) [[unlikely]] m_log->add(ray, false);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    to_embree(ray, rh.ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(m_impl->top, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    hit.t = rh.ray.tfar;
    hit.uv = vec2(rh.hit.u, rh.hit.v);
    hit.ng = vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    hit.geometry = rh.hit.geomID;
    hit.primitive = rh.hit.primID;
    hit.instance = instance_index(rh.hit.instID[0], m_impl->first_instance);
    return true;
}

bool EmbreeScene::occluded(const Ray& ray) const {
    if (m_log) [[unlikely]] m_log->add(ray, true);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r;
    to_embree(ray, r);
    rtcOccluded1(m_impl->top, &ctx, &r);
    return r.tfar < 0;
}

void EmbreeScene::intersect_packets(const Ray* rays, RayHit* hits, size_t n) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (size_t base = 0; base < n; base += 8) {
        alignas(32) RTCRayHit8 p;
        alignas(32) int valid[8];
        for (int k = 0; k < 8; ++k) {
            const size_t i = base + size_t(k);
            valid[k] = i < n ? -1 : 0;
            const Ray& r = rays[i < n ? i : base];
            p.ray.org_x[k] = r.origin.x;
            p.ray.org_y[k] = r.origin.y;
            p.ray.org_z[k] = r.origin.z;
            p.ray.dir_x[k] = r.direction.x;
            p.ray.dir_y[k] = r.direction.y;
            p.ray.dir_z[k] = r.direction.z;
            p.ray.tnear[k] = r.tmin;
            p.ray.tfar[k] = r.tmax;
            p.ray.time[k] = r.time;
            p.ray.mask[k] = 0xffffffffu;
            p.ray.id[k] = unsigned(k);
            p.ray.flags[k] = 0;
            p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            p.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect8(valid, m_impl->top, &ctx, &p);
        for (int k = 0; k < 8 && base + size_t(k) < n; ++k) {
            RayHit& h = hits[base + size_t(k)];
            h.geometry = p.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? kNoId : p.hit.geomID[k];
            h.t = p.ray.tfar[k];
            h.uv = vec2(p.hit.u[k], p.hit.v[k]);
            h.ng = vec3(p.hit.Ng_x[k], p.hit.Ng_y[k], p.hit.Ng_z[k]);
            h.primitive = p.hit.primID[k];
            h.instance = instance_index(p.hit.instID[0][k], m_impl->first_instance);
        }
    }
}

void EmbreeScene::intersect_stream(const Ray* rays, RayHit* hits, size_t n, bool coherent) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    constexpr size_t kChunk = 256;
    RTCRayHit batch[kChunk];
    for (size_t base = 0; base < n; base += kChunk) {
        const size_t m = std::min(kChunk, n - base);
        for (size_t k = 0; k < m; ++k) {
            to_embree(rays[base + k], batch[k].ray);
            batch[k].hit.geomID = RTC_INVALID_GEOMETRY_ID;
            batch[k].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect1M(m_impl->top, &ctx, batch, unsigned(m), sizeof(RTCRayHit));
        for (size_t k = 0; k < m; ++k) {
            RayHit& h = hits[base + k];
            const RTCRayHit& e = batch[k];
            h.geometry = e.hit.geomID == RTC_INVALID_GEOMETRY_ID ? kNoId : e.hit.geomID;
            h.t = e.ray.tfar;
            h.uv = vec2(e.hit.u, e.hit.v);
            h.ng = vec3(e.hit.Ng_x, e.hit.Ng_y, e.hit.Ng_z);
            h.primitive = e.hit.primID;
            h.instance = instance_index(e.hit.instID[0], m_impl->first_instance);
        }
    }
}

vec3 EmbreeScene::bounds_min() const {
    RTCBounds b;
    rtcGetSceneBounds(m_impl->top, &b);
    return vec3(b.lower_x, b.lower_y, b.lower_z);
}

vec3 EmbreeScene::bounds_max() const {
    RTCBounds b;
    rtcGetSceneBounds(m_impl->top, &b);
    return vec3(b.upper_x, b.upper_y, b.upper_z);
}

}  // namespace mstamp::render
