// The path tracer: BSDF sampling and light sampling combined by the power heuristic,
// Beer–Lambert absorption along every segment inside dielectrics (a medium stack),
// light seen straight through dielectrics (transparent shadows) counted once,
// stochastic opacity, Russian roulette.
#include "render/integrator.h"

namespace mstamp::render {

namespace {

constexpr uint32_t kCameraDimensions = 4;
constexpr uint32_t kDimensionsPerBounce = 8;
constexpr uint32_t kOpacityDimensionBase = 1u << 20;
constexpr int kMaxTransparentCrossings = 64;
// The shutter time of a path (drawn only in scenes with motion blur, so still scenes keep
// their sample sequences).
constexpr uint32_t kTimeDimension = 1u << 21;

// Radiance arriving along an escaping direction from the environment and every sun disk,
// weighted against light sampling unless the previous bounce could not sample lights.
vec3 escaped_radiance(const Scene& scene, const vec3& dir, bool use_mis, float bsdf_pdf) {
    const float select = scene.light_count() > 0 ? 1.0f / float(scene.light_count()) : 0.0f;
    vec3 L(0.0f);
    const EnvironmentLight& env = scene.environment();
    if (!env.is_black()) {
        const vec3 le = env.radiance(dir);
        L += use_mis ? le * power_heuristic(bsdf_pdf, select * env.pdf(dir)) : le;
    }
    for (const SunLight& sun : scene.suns()) {
        const vec3 le = sun.radiance(dir);
        if (max_component(le) <= 0) continue;
        L += use_mis ? le * power_heuristic(bsdf_pdf, select * sun.pdf(dir)) : le;
    }
    return L;
}

// Chooses one light uniformly and samples it.
bool sample_light(const Scene& scene, const vec3& p, float time, float u_select, const vec2& u, LightSample& ls) {
    const int n = scene.light_count();
    if (n == 0) return false;
    int i = std::min(n - 1, int(u_select * float(n)));
    const float u_reuse = u_select * float(n) - float(i);  // the remainder picks the triangle
    bool ok = false;
    if (i < int(scene.suns().size())) {
        ok = scene.suns()[size_t(i)].sample(u, ls);
    } else {
        i -= int(scene.suns().size());
        if (!scene.area_lights().is_empty() && i == 0) ok = scene.area_lights().sample(p, time, u_reuse, u, ls);
        else ok = scene.environment().sample(u, ls);
    }
    if (!ok) return false;
    ls.pdf /= float(n);
    return ls.pdf > 0 && max_component(ls.radiance) > 0;
}

}  // namespace

PathResult trace_path(const Scene& scene, const vec2& raster, Sampler& sampler) {
    PathResult result;
    const RenderSettings& settings = scene.settings();
    const vec2 jitter = sampler.get_2d();
    // Dimensions 2–3 belong to the lens; a pinhole leaves them unused.
    const vec2 lens = scene.camera().has_lens() ? sampler.get_2d() : vec2(0.5f);
    const CameraRay cam = scene.camera().generate_ray(raster + jitter, lens);
    float time = 0;
    if (scene.has_motion_blur()) {
        sampler.set_dimension(kTimeDimension);
        time = sampler.get_1d();
    }
    Ray ray{cam.origin, cam.direction, 0.0f, std::numeric_limits<float>::infinity(), time};

    vec3 L(0.0f), beta(1.0f);
    bool specular_bounce = false;
    float prev_pdf = 0;
    vec3 prev_p(0.0f);
    int depth = 0;
    int crossings = 0;
    const float select = scene.light_count() > 0 ? 1.0f / float(scene.light_count()) : 0.0f;

    MediumStack media;  // the dielectrics the path is inside (the camera is in none)
    // With transparent shadows a vertex's light sample counts the light that reaches it
    // straight through dielectrics; the path that refracts through them instead would count
    // the same light again. `chain`: since its last vertex on another surface the path has
    // crossed dielectrics only by refraction; `seen_through`: it has crossed at least one so.
    // Light such a path reaches (an escape, a sampled emitter, a refracted light sample) was
    // counted at that vertex, and is not counted again.
    bool chain = false, seen_through = false;

    while (true) {
        SurfacePoint sp;
        ++result.rays;
        const bool hit = scene.intersect(ray, sp);
        if (hit && chain && !seen_through && sp.material->is_dielectric() && max_component(beta) > 0) {
            // The BSDF's half of the straight-through light sample: the sampled direction
            // followed straight on through the dielectrics, as a shadow ray is, to the sky and
            // the suns, weighted against light sampling. (Area lights seen through a
            // dielectric are left to light sampling alone.)
            ++result.rays;
            const vec3 tr = scene.transmittance(Ray{ray.origin, ray.direction, 0.0f, std::numeric_limits<float>::infinity(), time}, media);
            if (max_component(tr) > 0) L += beta * tr * escaped_radiance(scene, ray.direction, !specular_bounce, prev_pdf);
        }
        // The segment just travelled is absorbed by the medium it crossed; a path lost to
        // infinity inside an absorbing one brings nothing back.
        beta *= media.attenuation(hit ? sp.t : std::numeric_limits<float>::infinity());
        if (!hit) {
            if (max_component(beta) > 0 && !seen_through)
                L += beta * escaped_radiance(scene, ray.direction, depth > 0 && !specular_bounce, prev_pdf);
            break;
        }
        const vec3 wo = -ray.direction;
        const Material& material = *sp.material;
        const bool is_front = glm::dot(wo, sp.ng) > 0;

        // Stochastic transparency: pass through without counting a bounce.
        const float opacity = material.opacity(sp.uv) * sp.opacity;
        if (opacity < 1) {
            sampler.set_dimension(kOpacityDimensionBase + uint32_t(crossings));
            if (sampler.get_1d() >= opacity && crossings < kMaxTransparentCrossings) {
                ++crossings;
                ray.origin = offset_ray_origin(sp.p, sp.error, sp.ng, ray.direction);
                continue;
            }
        }

        if (depth == 0) {
            result.has_hit = true;
            result.alpha = 1;
            result.normal = sp.ns;
            result.depth = scene.camera().view_depth(sp.p);
            result.stamp_id = sp.stamp_id;
            result.cluster_id = sp.cluster_id;
            result.brush_id = sp.brush_id;
        }

        if (material.is_emissive() && is_front && !(seen_through && sp.light_index != kNoId)) {
            const vec3 le = material.emission(sp.uv);
            if (depth == 0 || specular_bounce || sp.light_index == kNoId) {
                L += beta * le;
            } else {
                const float light_pdf = select * scene.area_lights().pdf(sp.light_index, prev_p, sp.p, time);
                L += beta * le * power_heuristic(prev_pdf, light_pdf);
            }
        }
        if (depth >= settings.max_depth) break;

        const Bsdf bsdf = material.bsdf(sp.uv, sp.tint);
        if (depth == 0) result.albedo = bsdf.albedo();

        // Shading frame: reflective materials are two-sided (turned to the viewer); dielectrics
        // keep the outward normal so that +z is outside.
        vec3 ng = sp.ng, ns = sp.ns;
        if (!material.is_dielectric()) {
            if (!is_front) {
                ng = -ng;
                ns = -ns;
            }
            if (glm::dot(wo, ns) <= 0) ns = ng;
        }
        const ShadingFrame frame(ns);
        const vec3 wo_local = frame.to_local(wo);

        // The last vertex (the next would be past max_depth): its light sample is its only
        // estimate of direct light (weight 1) and no ray is cast past it just to find the
        // emission a light sample already counts. Not where the BSDF is a delta (light
        // sampling cannot see through it) or light sampling misses an emitter.
        const bool last = depth + 1 >= settings.max_depth && !bsdf.is_delta() && scene.lights_cover_emitters();

        // Fixed dimensions per bounce: (light choice, lobe choice), light point, BSDF direction,
        // and Russian roulette. Each is drawn only where this vertex reads it (a number drawn
        // is the same either way: its dimension is fixed), so a Lambert surface lit by one
        // sun pays for no choice, a zero-size sun for no light point, the last vertex for no
        // direction.
        const uint32_t bounce_dimension = kCameraDimensions + kDimensionsPerBounce * uint32_t(depth);
        const bool light_sampled = !bsdf.is_delta() && scene.light_count() > 0;
        const bool choice_used = (light_sampled && scene.light_choice_is_used()) ||
                                 (!last && bsdf.kind() != Bsdf::Kind::Lambert);
        const vec2 u_choice = choice_used ? sampler.get_2d_at(bounce_dimension) : vec2(0.0f);
        const float u_light_select = u_choice.x, u_lobe = u_choice.y;
        const vec2 u_light = light_sampled && scene.light_point_is_used() ? sampler.get_2d_at(bounce_dimension + 2) : vec2(0.0f);
        const vec2 u_bsdf = last ? vec2(0.0f) : sampler.get_2d_at(bounce_dimension + 4);

        // Next-event estimation.
        LightSample ls;
        if (light_sampled && sample_light(scene, sp.p, time, u_light_select, u_light, ls)) {
            const vec3 wi_local = frame.to_local(ls.wi);
            const bool refracted_light = chain && wi_local.z * wo_local.z < 0;
            // Geometric and shading hemispheres must agree, or shading normals leak light.
            if ((glm::dot(ls.wi, ng) > 0) == (wi_local.z > 0) && !refracted_light) {
                const vec3 f = bsdf.eval(wo_local, wi_local) * std::abs(wi_local.z);
                if (max_component(f) > 0) {
                    const vec3 origin = offset_ray_origin(sp.p, sp.error, ng, ls.wi);
                    const float tmax = std::isinf(ls.distance) ? ls.distance
                                                               : glm::length(sp.p + ls.wi * ls.distance - origin) * (1.0f - 1e-4f);
                    ++result.rays;
                    bool through_dielectric = false;
                    const vec3 tr = scene.transmittance(Ray{origin, ls.wi, 0.0f, tmax, time}, media, &through_dielectric);
                    if (max_component(tr) > 0) {
                        // An area light seen straight through a dielectric has no BSDF-sampled
                        // counterpart (that path refracts and is not counted): weight 1. The
                        // sky and the suns have one (above).
                        const bool alone = through_dielectric && !std::isinf(ls.distance);
                        const float w = ls.is_delta || alone || last ? 1.0f : power_heuristic(ls.pdf, bsdf.pdf(wo_local, wi_local));
                        L += beta * f * ls.radiance * (tr * w / ls.pdf);
                    }
                }
            }
        }

        if (last) break;

        // Continue the path by sampling the BSDF.
        BsdfSample bs;
        if (!bsdf.sample(wo_local, u_lobe, u_bsdf, bs)) break;
        const vec3 wi = frame.to_world(bs.wi);
        if ((glm::dot(wi, ng) > 0) != (bs.wi.z > 0)) break;
        beta *= bs.f * (std::abs(bs.wi.z) / bs.pdf);
        if (max_component(beta) <= 0) break;
        // Through a dielectric's surface: into it from its front, out of it from its back.
        if (material.is_dielectric() && (glm::dot(wi, sp.ng) > 0) != is_front) {
            if (is_front) media.enter(&material);
            else media.leave(&material);
        }
        if (!material.is_dielectric()) {
            chain = settings.transparent_shadows;  // (only dielectrics have delta lobes)
            seen_through = false;
        } else if (!bs.is_transmission) {
            chain = seen_through = false;
        } else {
            seen_through = chain;
        }
        specular_bounce = bs.is_delta;
        prev_pdf = bs.pdf;
        prev_p = sp.p;
        ray = Ray{offset_ray_origin(sp.p, sp.error, ng, wi), wi, 0.0f, std::numeric_limits<float>::infinity(), time};
        ++depth;

        if (depth >= settings.rr_depth) {
            const float q = std::max(0.0f, 1.0f - max_component(beta));
            sampler.set_dimension(bounce_dimension + 6);
            if (q > 0 && sampler.get_1d() < q) break;
            beta /= 1.0f - q;
        }
    }
    if (settings.clamp > 0) {
        const float lum = luminance(L);
        if (lum > settings.clamp) L *= settings.clamp / lum;
    }
    result.radiance = L;
    return result;
}

}  // namespace mstamp::render
