// Scattering functions at a surface point: Lambert, glTF metallic-roughness and dielectric.
#pragma once

#include "render/math.h"

namespace mstamp::render {

/// A sampled direction with its BSDF value and density. For a delta lobe `pdf` is the discrete
/// probability of the lobe and `f` is the value that, divided by that probability and multiplied
/// by |cos θi|, gives the lobe's throughput.
struct BsdfSample {
    vec3 wi{0.0f};
    vec3 f{0.0f};
    float pdf = 0;
    bool is_delta = false;
    bool is_transmission = false;
    float etap = 1;  ///< relative index crossed (1 for reflection)
};

/// A BSDF in the z-up local shading frame. Lambert and metallic-roughness are one-sided (both
/// directions above the surface; the integrator flips the frame towards the viewer). The
/// dielectric is two-sided: +z is the outside, eta = inside index / outside index. `eval`
/// returns f (without the cosine), `pdf` the solid-angle density of `sample`.
class Bsdf {
public:
    enum class Kind { Lambert, MetallicRoughness, Dielectric };

    static Bsdf lambert(const vec3& albedo);
    /// glTF 2.0 metallic-roughness: GGX specular (alpha = roughness²) over a Lambert base,
    /// mixed by Schlick Fresnel with F0 = 0.04 for the dielectric part and base colour for metal.
    static Bsdf metallic_roughness(const vec3& base_color, float metallic, float roughness);
    /// Smooth (roughness below 1e-3, delta lobes) or rough (GGX, Walter et al. 2007) dielectric.
    static Bsdf dielectric(float eta, float roughness);

    Kind kind() const { return m_kind; }
    vec3 eval(const vec3& wo, const vec3& wi) const;
    float pdf(const vec3& wo, const vec3& wi) const;
    /// Samples wi given wo, a 1D sample `uc` (lobe choice) and a 2D sample `u`.
    bool sample(const vec3& wo, float uc, const vec2& u, BsdfSample& out) const;
    /// True when every lobe is a delta (no light sampling possible).
    bool is_delta() const { return m_kind == Kind::Dielectric && m_alpha == 0; }
    /// The albedo written to the albedo AOV.
    vec3 albedo() const { return m_kind == Kind::Dielectric ? vec3(1.0f) : m_color; }

private:
    Bsdf(Kind kind, const vec3& color, float metallic, float alpha, float eta)
        : m_kind(kind), m_color(color), m_metallic(metallic), m_alpha(alpha), m_eta(eta) {}

    vec3 eval_metallic_roughness(const vec3& wo, const vec3& wi) const;
    float pdf_metallic_roughness(const vec3& wo, const vec3& wi) const;
    bool sample_metallic_roughness(const vec3& wo, float uc, const vec2& u, BsdfSample& out) const;
    float specular_probability(const vec3& wo) const;

    vec3 eval_dielectric(const vec3& wo, const vec3& wi) const;
    float pdf_dielectric(const vec3& wo, const vec3& wi) const;
    bool sample_dielectric(const vec3& wo, float uc, const vec2& u, BsdfSample& out) const;

    Kind m_kind;
    vec3 m_color;
    float m_metallic;
    float m_alpha;
    float m_eta;
};

}  // namespace mstamp::render
