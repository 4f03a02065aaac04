// Smooth and rough (GGX, Walter et al. 2007) dielectric interfaces: Fresnel-weighted
// reflection and refraction, radiance scaled by 1/η² on refraction.
#include "render/bsdf.h"
#include "render/microfacet.h"

namespace mstamp::render {

namespace {

// The generalised half vector of (wo, wi), facing +z, and the relative index on wi's side.
bool half_vector(const vec3& wo, const vec3& wi, float eta, vec3& wm, float& etap) {
    const bool is_reflection = wo.z * wi.z > 0;
    etap = is_reflection ? 1.0f : (wo.z > 0 ? eta : 1.0f / eta);
    wm = wi * etap + wo;
    if (wi.z == 0 || wo.z == 0 || glm::dot(wm, wm) == 0) return false;
    wm = glm::normalize(wm);
    if (wm.z < 0) wm = -wm;
    // Microfacets facing away from either direction contribute nothing.
    return glm::dot(wm, wi) * wi.z >= 0 && glm::dot(wm, wo) * wo.z >= 0;
}

}  // namespace

vec3 Bsdf::eval_dielectric(const vec3& wo, const vec3& wi) const {
    if (m_alpha == 0 || m_eta == 1) return vec3(0.0f);
    vec3 wm;
    float etap;
    if (!half_vector(wo, wi, m_eta, wm, etap)) return vec3(0.0f);
    const Ggx ggx(m_alpha);
    const float f = fresnel_dielectric(glm::dot(wo, wm), m_eta);
    if (wo.z * wi.z > 0) return vec3(ggx.d(wm) * ggx.g(wo, wi) * f / std::abs(4.0f * wi.z * wo.z));
    const float denom = sqr(glm::dot(wi, wm) + glm::dot(wo, wm) / etap) * wi.z * wo.z;
    const float ft = ggx.d(wm) * (1.0f - f) * ggx.g(wo, wi) *
                     std::abs(glm::dot(wi, wm) * glm::dot(wo, wm) / denom) / sqr(etap);
    return vec3(ft);
}

float Bsdf::pdf_dielectric(const vec3& wo, const vec3& wi) const {
    if (m_alpha == 0 || m_eta == 1) return 0;
    vec3 wm;
    float etap;
    if (!half_vector(wo, wi, m_eta, wm, etap)) return 0;
    const Ggx ggx(m_alpha);
    const float r = fresnel_dielectric(glm::dot(wo, wm), m_eta);
    if (wo.z * wi.z > 0) return ggx.d_visible(wo, wm) / (4.0f * std::abs(glm::dot(wo, wm))) * r;
    const float dwm_dwi = std::abs(glm::dot(wi, wm)) / sqr(glm::dot(wi, wm) + glm::dot(wo, wm) / etap);
    return ggx.d_visible(wo, wm) * dwm_dwi * (1.0f - r);
}

bool Bsdf::sample_dielectric(const vec3& wo, float uc, const vec2& u, BsdfSample& out) const {
    if (wo.z == 0) return false;
    if (m_alpha == 0 || m_eta == 1) {
        const float r = m_eta == 1 ? 0.0f : fresnel_dielectric(wo.z, m_eta);
        if (uc < r) {
            out.wi = vec3(-wo.x, -wo.y, wo.z);
            out.f = vec3(r / std::abs(out.wi.z));
            out.pdf = r;
            out.is_transmission = false;
            out.etap = 1;
        } else {
            float etap;
            if (!refract(wo, vec3(0, 0, 1), m_eta, etap, out.wi)) return false;
            out.f = vec3((1.0f - r) / std::abs(out.wi.z) / sqr(etap));
            out.pdf = 1.0f - r;
            out.is_transmission = true;
            out.etap = etap;
        }
        out.is_delta = true;
        return out.pdf > 0;
    }
    const Ggx ggx(m_alpha);
    // The sampled normal faces +z; Fresnel and refraction read the side from dot(wo, wm).
    const vec3 wm = ggx.sample_visible(wo, u);
    const float r = fresnel_dielectric(glm::dot(wo, wm), m_eta);
    if (uc < r) {
        out.wi = reflect(wo, wm);
        if (wo.z * out.wi.z <= 0) return false;
        out.is_transmission = false;
        out.etap = 1;
    } else {
        float etap;
        if (!refract(wo, wm, m_eta, etap, out.wi)) return false;
        if (wo.z * out.wi.z >= 0 || out.wi.z == 0) return false;
        out.is_transmission = true;
        out.etap = etap;
    }
    out.is_delta = false;
    out.f = eval_dielectric(wo, out.wi);
    out.pdf = pdf_dielectric(wo, out.wi);
    return out.pdf > 0;
}

}  // namespace mstamp::render
