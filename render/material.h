// Materials resolved for rendering: textures looked up, BSDF built at a surface point.
#pragma once

#include <cmath>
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

/// The dielectrics a path is inside, innermost last (a fish in water in a glass tank): the
/// innermost one's absorption applies along every segment travelled. Entering a dielectric
/// through its front face pushes it, leaving it through its back face takes it off wherever it
/// is (surfaces need not nest perfectly); leaving one never entered changes nothing. Four
/// levels; a fifth is not recorded.
class MediumStack {
public:
    const Material* inner() const { return m_size > 0 ? m_media[m_size - 1] : nullptr; }
    void enter(const Material* m) {
        if (m_size < kDepth) m_media[m_size++] = m;
    }
    void leave(const Material* m) {
        for (int i = m_size - 1; i >= 0; --i)
            if (m_media[i] == m) {
                for (int j = i; j + 1 < m_size; ++j) m_media[j] = m_media[j + 1];
                --m_size;
                return;
            }
    }
    /// exp(−absorption × distance) of the innermost medium (1 outside any): an infinite
    /// distance through an absorbing channel gives 0.
    vec3 attenuation(float distance) const {
        const Material* m = inner();
        if (!m || !m->has_absorption()) return vec3(1.0f);
        vec3 a(1.0f);
        for (int c = 0; c < 3; ++c)
            if (m->absorption()[c] > 0) a[c] = std::exp(-m->absorption()[c] * distance);
        return a;
    }

private:
    static constexpr int kDepth = 4;
    const Material* m_media[kDepth] = {};
    int m_size = 0;
};

}  // namespace mstamp::render
