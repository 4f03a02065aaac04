// Ray casting against triangle meshes, spheres and single-level instances through Embree.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "render/math.h"
#include "render/scene_desc.h"

namespace mstamp::render {

class EmbreeDevice;

inline constexpr uint32_t kNoId = 0xffffffffu;

/// A ray segment [tmin, tmax] along a (not necessarily unit) direction, at `time` in [0, 1]
/// between shutter open and close (motion blur).
struct Ray {
    vec3 origin{0.0f};
    vec3 direction{0.0f, 0.0f, 1.0f};
    float tmin = 0;
    float tmax = std::numeric_limits<float>::infinity();
    float time = 0;
};

/// The closest hit: distance, barycentrics (u, v) of vertices 1 and 2, unnormalised geometric
/// normal in the space of the hit geometry, and ids. `instance` is kNoId for world geometry;
/// otherwise `geometry` indexes the instance's prototype.
struct RayHit {
    float t = 0;
    vec2 uv{0.0f};
    vec3 ng{0.0f};
    uint32_t geometry = kNoId;
    uint32_t primitive = kNoId;
    uint32_t instance = kNoId;
};

/// The meshes and sphere sets of one Embree scene; geometry ids are the mesh indices followed by
/// the sphere-set indices. Pointers must outlive the EmbreeScene.
struct GeometryList {
    std::vector<const MeshDesc*> meshes;
    std::vector<const SphereSetDesc*> spheres;
};

/// A committed Embree scene placed by instances (a BLAS), built once at high quality and
/// shared by the top-level scenes of any number of frames. Data must be validated before.
class EmbreePrototype {
public:
    /// Builds and commits the scene of `list`; `where` names it in Embree error messages.
    EmbreePrototype(std::shared_ptr<EmbreeDevice> device, const GeometryList& list, const std::string& where);
    ~EmbreePrototype();
    EmbreePrototype(const EmbreePrototype&) = delete;
    EmbreePrototype& operator=(const EmbreePrototype&) = delete;

private:
    friend class EmbreeScene;
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

struct RayLog;  // render/ray_log.h

/// A committed Embree scene: world geometry plus one instance geometry per InstanceDesc, whose
/// `prototype` indexes `prototypes` (built before, kept alive by the caller while this scene
/// lives); the top level is built at low quality as a dynamic scene. Data must be validated
/// before (Embree drops NaN primitives silently). Thread safe queries.
class EmbreeScene {
public:
    EmbreeScene(std::shared_ptr<EmbreeDevice> device, const GeometryList& world,
                const std::vector<const EmbreePrototype*>& prototypes, const std::vector<InstanceDesc>& instances);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    /// Closest hit along `ray`; false when it escapes.
    bool intersect(const Ray& ray, RayHit& hit) const;
    /// True when anything lies on the segment [tmin, tmax].
    bool occluded(const Ray& ray) const;

    /// Closest hits of `n` rays cast as 8-wide packets (coherent flag set) — for benchmarks.
    void intersect_packets(const Ray* rays, RayHit* hits, size_t n) const;
    /// Closest hits of `n` rays through Embree's stream API (rtcIntersect1M) — for benchmarks.
    void intersect_stream(const Ray* rays, RayHit* hits, size_t n, bool coherent) const;

    /// Scene-space bounds of everything (for distant-light sampling).
    vec3 bounds_min() const;
    vec3 bounds_max() const;

    /// For benchmarks: while a log is set, every ray intersect() and occluded() trace is
    /// recorded into it, so that Embree alone can be timed casting exactly the renderer's
    /// rays. Set it only while no query runs; nullptr stops recording.
    void set_ray_log(RayLog* log) const { m_log = log; }

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    mutable RayLog* m_log = nullptr;
};

}  // namespace mstamp::render
