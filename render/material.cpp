// Material validation, texture binding and BSDF construction.
#include "render/material.h"

#include <glm/vec4.hpp>

#include "core/error.h"

namespace mstamp::render {

namespace {
void require(bool ok, const std::string& where, const std::string& message) {
    if (!ok) throw Error(where, message);
}
bool nonneg_finite(const vec3& v) { return is_finite(v) && v.x >= 0 && v.y >= 0 && v.z >= 0; }
}  // namespace

Material::Material(const MaterialDesc& desc, TextureCache& cache, const std::string& where) : m_desc(desc) {
    require(nonneg_finite(desc.base_color), where + "/base_color", "must be finite and >= 0");
    require(desc.metallic >= 0 && desc.metallic <= 1, where + "/metallic", "must be in [0, 1]");
    require(desc.roughness >= 0 && desc.roughness <= 1, where + "/roughness", "must be in [0, 1]");
    require(std::isfinite(desc.ior) && desc.ior > 0, where + "/ior", "must be > 0");
    require(nonneg_finite(desc.absorption), where + "/absorption", "must be finite and >= 0");
    require(nonneg_finite(desc.emission), where + "/emission", "must be finite and >= 0");
    require(desc.opacity >= 0 && desc.opacity <= 1, where + "/opacity", "must be in [0, 1]");
    if (!desc.base_color_texture.empty()) {
        m_base = cache.get(desc.base_color_texture, true, where + "/base_color_texture");
        for (const glm::vec4& t : m_base->texels())
            if (t.w < 1) m_has_alpha_texture = true;
    }
    if (!desc.metallic_roughness_texture.empty())
        m_metallic_roughness = cache.get(desc.metallic_roughness_texture, false, where + "/metallic_roughness_texture");
    if (!desc.emission_texture.empty())
        m_emission = cache.get(desc.emission_texture, true, where + "/emission_texture");
    m_is_emissive = max_component(desc.emission) > 0;
}

Bsdf Material::bsdf(const vec2& uv, const vec3& tint) const {
    vec3 base = m_desc.base_color * tint;
    if (m_base) base *= vec3(m_base->lookup(uv));
    switch (m_desc.type) {
        case MaterialDesc::Type::Lambert: return Bsdf::lambert(base);
        case MaterialDesc::Type::MetallicRoughness: {
            float metallic = m_desc.metallic, roughness = m_desc.roughness;
            if (m_metallic_roughness) {
                const glm::vec4 t = m_metallic_roughness->lookup(uv);
                roughness *= t.y;
                metallic *= t.z;
            }
            return Bsdf::metallic_roughness(base, metallic, roughness);
        }
        case MaterialDesc::Type::Dielectric: return Bsdf::dielectric(m_desc.ior, m_desc.roughness);
    }
    return Bsdf::lambert(base);
}

vec3 Material::emission(const vec2& uv) const {
    if (!m_is_emissive) return vec3(0.0f);
    return m_emission ? m_desc.emission * vec3(m_emission->lookup(uv)) : m_desc.emission;
}

float Material::opacity(const vec2& uv) const {
    float a = m_desc.opacity;
    if (m_has_alpha_texture) a *= m_base->lookup(uv).w;
    return a;
}

}  // namespace mstamp::render
