// A scene ready to render: validated description, Embree geometry, materials and lights.
#pragma once

#include <memory>
#include <vector>

#include <glm/mat3x3.hpp>

#include "render/camera.h"
#include "render/embree_scene.h"
#include "render/light.h"
#include "render/material.h"
#include "render/motion.h"
#include "render/prototype.h"
#include "render/scene_desc.h"

namespace mstamp::render {

/// What a ray hit, in world space. `ng` is the unit geometric normal (winding order, turned to
/// agree with the vertex normals when given); `ns` the unit shading normal on the same side.
struct SurfacePoint {
    vec3 p{0.0f};
    vec3 error{0.0f};  ///< componentwise bound on |p − the true surface point| (float rounding)
    vec3 ng{0.0f, 0.0f, 1.0f};
    vec3 ns{0.0f, 0.0f, 1.0f};
    vec2 uv{0.0f};
    float t = 0;
    const Material* material = nullptr;
    int stamp_id = -1;
    int cluster_id = -1;
    int brush_id = -1;
    vec3 tint{1.0f};     ///< the instance's tint: multiplies the material's base colour
    float opacity = 1;   ///< the instance's opacity: multiplies the material's
    uint32_t light_index = kNoId;  ///< index in the area lights when this triangle is one
};

/// The built scene. Construction validates everything (bad input → mstamp::Error naming the
/// record, e.g. "meshes/2 (floor): vertex 17 position is not finite"), loads textures and maps,
/// and commits the Embree scene. Queries are thread safe.
class Scene {
public:
    /// `shared` are prototypes built before (kept across frames by a cache): instance
    /// `prototype` indices run over desc.prototypes first, then `shared`. The scene keeps them
    /// alive while it lives.
    explicit Scene(SceneDesc desc, std::vector<std::shared_ptr<const Prototype>> shared = {});
    ~Scene();

    const RenderSettings& settings() const { return m_desc.settings; }
    const Camera& camera() const { return *m_camera; }
    const EmbreeScene& rays() const { return *m_rays; }

    /// Closest surface along `ray`.
    bool intersect(const Ray& ray, SurfacePoint& sp) const;
    /// What reaches the end of a shadow ray leaving from inside `media`: 0 where something
    /// opaque is in the way; partly transparent surfaces let (1 − opacity) through; with
    /// settings.transparent_shadows a dielectric lets its Fresnel transmission through at each
    /// crossing (the ray goes on straight, without refracting) and is entered or left as a
    /// medium. Along every segment the innermost medium absorbs, exp(−absorption × length).
    /// `through_dielectric`, when given, says whether the ray crossed a dielectric so.
    vec3 transmittance(const Ray& ray, const MediumStack& media = {},
                       bool* through_dielectric = nullptr) const;
    bool has_transparency() const { return m_has_transparency; }
    /// True when light sampling knows every emitter (the sky, the suns and every emissive
    /// triangle; emissive spheres are only found by rays).
    bool lights_cover_emitters() const { return m_lights_cover_emitters; }
    /// True when an instance or a mesh moves over the shutter: rays then carry a time.
    bool has_motion_blur() const { return m_has_motion_blur; }

    const AreaLights& area_lights() const { return *m_area_lights; }
    const std::vector<SunLight>& suns() const { return m_suns; }
    const EnvironmentLight& environment() const { return *m_environment; }
    /// Number of lights chosen between uniformly by next-event estimation (area set, suns, env).
    int light_count() const { return m_light_count; }
    /// True when next-event estimation reads its light-choice number: more than one light,
    /// or area lights (the choice's remainder picks their triangle).
    bool light_choice_is_used() const { return m_light_count > 1 || !m_area_lights->is_empty(); }
    /// True when a light sample reads its 2D point: some light is not a sun of zero size.
    bool light_point_is_used() const { return m_light_point_is_used; }

private:
    struct GeometryRecord {
        const MeshDesc* mesh = nullptr;
        const SphereSetDesc* spheres = nullptr;
        const Material* material = nullptr;
        uint32_t light_offset = kNoId;
    };
    struct InstanceRecord {
        const Prototype* prototype;
        glm::mat4 to_world;
        glm::mat4 to_object;
        glm::mat3 normal_to_world;
        // For the error bound of points on it (instance_point_error): |to_world| by element,
        // |to_world|·|to_object|, and the translations' share.
        glm::mat3 abs_linear;
        glm::mat3 abs_round_trip;
        vec3 abs_translation_error;
        int stamp_id, cluster_id, brush_id;
        vec3 tint;
        float opacity;
        bool has_motion_blur;
        TrsTransform open, close;  // when has_motion_blur
        uint32_t light_offset = kNoId;  // its first triangle in the area lights, if it emits
    };

    void fill(const RayHit& hit, const Ray& ray, SurfacePoint& sp) const;
    static vec3 instance_point_error(const InstanceRecord& inst, const vec3& p_object, const vec3& error_object,
                                     const vec3& p_world);

    SceneDesc m_desc;
    TextureCache m_textures;
    std::vector<std::shared_ptr<const Material>> m_materials;
    std::unique_ptr<Camera> m_camera;
    std::vector<GeometryRecord> m_world;
    std::vector<std::shared_ptr<const Prototype>> m_prototypes;
    std::vector<InstanceRecord> m_instances;
    std::unique_ptr<EmbreeScene> m_rays;
    std::unique_ptr<AreaLights> m_area_lights;
    std::vector<SunLight> m_suns;
    std::unique_ptr<EnvironmentLight> m_environment;
    int m_light_count = 0;
    bool m_has_transparency = false;
    bool m_lights_cover_emitters = true;
    bool m_light_point_is_used = false;
    bool m_has_motion_blur = false;
};

}  // namespace mstamp::render
