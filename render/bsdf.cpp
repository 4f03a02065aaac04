// Lambert and glTF metallic-roughness BSDFs and the dispatch over kinds.
#include "render/bsdf.h"

#include "render/microfacet.h"

namespace mstamp::render {

namespace {
constexpr float kMinAlpha = 2e-3f;
}

Bsdf Bsdf::lambert(const vec3& albedo) { return Bsdf(Kind::Lambert, albedo, 0, 1, 1); }

Bsdf Bsdf::metallic_roughness(const vec3& base_color, float metallic, float roughness) {
    const float r = std::clamp(roughness, 0.0f, 1.0f);
    return Bsdf(Kind::MetallicRoughness, base_color, std::clamp(metallic, 0.0f, 1.0f),
                std::max(kMinAlpha, r * r), 1);
}

Bsdf Bsdf::dielectric(float eta, float roughness) {
    const float r = std::clamp(roughness, 0.0f, 1.0f);
    const float alpha = r * r;
    return Bsdf(Kind::Dielectric, vec3(1.0f), 0, alpha < 1e-3f ? 0.0f : std::max(kMinAlpha, alpha), eta);
}

vec3 Bsdf::eval(const vec3& wo, const vec3& wi) const {
    switch (m_kind) {
        case Kind::Lambert:
            return wo.z > 0 && wi.z > 0 ? m_color * kInvPi : vec3(0.0f);
        case Kind::MetallicRoughness: return eval_metallic_roughness(wo, wi);
        case Kind::Dielectric: return eval_dielectric(wo, wi);
    }
    return vec3(0.0f);
}

float Bsdf::pdf(const vec3& wo, const vec3& wi) const {
    switch (m_kind) {
        case Kind::Lambert: return wo.z > 0 && wi.z > 0 ? wi.z * kInvPi : 0.0f;
        case Kind::MetallicRoughness: return pdf_metallic_roughness(wo, wi);
        case Kind::Dielectric: return pdf_dielectric(wo, wi);
    }
    return 0;
}

bool Bsdf::sample(const vec3& wo, float uc, const vec2& u, BsdfSample& out) const {
    switch (m_kind) {
        case Kind::Lambert: {
            if (wo.z <= 0) return false;
            out.wi = sample_cosine_hemisphere(u);
            if (out.wi.z <= 0) return false;
            out.f = m_color * kInvPi;
            out.pdf = out.wi.z * kInvPi;
            out.is_delta = out.is_transmission = false;
            out.etap = 1;
            return true;
        }
        case Kind::MetallicRoughness: return sample_metallic_roughness(wo, uc, u, out);
        case Kind::Dielectric: return sample_dielectric(wo, uc, u, out);
    }
    return false;
}

// --- glTF metallic-roughness (glTF 2.0 specification, appendix B) ---

float Bsdf::specular_probability(const vec3& wo) const {
    // Expected share of the specular lobe: Fresnel at normal view for the dielectric part.
    const float fd = fresnel_schlick(vec3(0.04f), wo.z).x;
    const float p = m_metallic + (1.0f - m_metallic) * fd;
    return m_metallic >= 1.0f ? 1.0f : std::clamp(p, 0.1f, 0.9f);
}

vec3 Bsdf::eval_metallic_roughness(const vec3& wo, const vec3& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return vec3(0.0f);
    const vec3 wh = glm::normalize(wo + wi);
    const float v_h = std::max(0.0f, glm::dot(wo, wh));
    const Ggx ggx(m_alpha);
    const float spec = ggx.d(wh) * ggx.g(wo, wi) / (4.0f * wo.z * wi.z);
    const float f_dielectric = fresnel_schlick(vec3(0.04f), v_h).x;
    const vec3 f_metal = fresnel_schlick(m_color, v_h);
    const vec3 dielectric = (1.0f - f_dielectric) * m_color * kInvPi + vec3(f_dielectric * spec);
    const vec3 metal = f_metal * spec;
    return (1.0f - m_metallic) * dielectric + m_metallic * metal;
}

float Bsdf::pdf_metallic_roughness(const vec3& wo, const vec3& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return 0;
    const vec3 wh = glm::normalize(wo + wi);
    const Ggx ggx(m_alpha);
    const float p_spec = specular_probability(wo);
    const float pdf_spec = ggx.d_visible(wo, wh) / (4.0f * std::abs(glm::dot(wo, wh)));
    return p_spec * pdf_spec + (1.0f - p_spec) * wi.z * kInvPi;
}

bool Bsdf::sample_metallic_roughness(const vec3& wo, float uc, const vec2& u, BsdfSample& out) const {
    if (wo.z <= 0) return false;
    const float p_spec = specular_probability(wo);
    if (uc < p_spec) {
        const vec3 wm = Ggx(m_alpha).sample_visible(wo, u);
        out.wi = reflect(wo, wm);
    } else {
        out.wi = sample_cosine_hemisphere(u);
    }
    if (out.wi.z <= 0) return false;
    out.f = eval_metallic_roughness(wo, out.wi);
    out.pdf = pdf_metallic_roughness(wo, out.wi);
    out.is_delta = out.is_transmission = false;
    out.etap = 1;
    return out.pdf > 0;
}

}  // namespace mstamp::render
