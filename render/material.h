// Materials resolved for rendering: textures looked up, BSDF built at a surface point.
#pragma once

#include <string>

#include "render/bsdf.h"
#include "render/scene_desc.h"
#include "render/texture.h"

namespace mstamp::render {

/// A validated material with its textures. Thread safe (read only after construction).
class Material {
public:
    /// Validates `desc` (throws mstamp::Error at `where`) and loads its textures through `cache`.
    Material(const MaterialDesc& desc, TextureCache& cache, const std::string& where);

    /// The BSDF at texture coordinate `uv`; `tint` multiplies the base colour (a stamp's tint).
    Bsdf bsdf(const vec2& uv, const vec3& tint = vec3(1.0f)) const;
    /// Emitted radiance at `uv` (front side).
    vec3 emission(const vec2& uv) const;
    /// Probability that a ray stops here (1 = opaque).
    float opacity(const vec2& uv) const;

    bool is_emissive() const { return m_is_emissive; }
    bool is_dielectric() const { return m_desc.type == MaterialDesc::Type::Dielectric; }
    bool has_transparency() const { return m_desc.opacity < 1 || m_has_alpha_texture; }
    float ior() const { return m_desc.ior; }
    const vec3& absorption() const { return m_desc.absorption; }
    bool has_absorption() const { return max_component(m_desc.absorption) > 0; }
    const std::string& name() const { return m_desc.name; }

private:
    MaterialDesc m_desc;
    const Texture* m_base = nullptr;
    const Texture* m_metallic_roughness = nullptr;
    const Texture* m_emission = nullptr;
    bool m_is_emissive = false;
    bool m_has_alpha_texture = false;
};

}  // namespace mstamp::render
