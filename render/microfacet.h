// The isotropic GGX (Trowbridge–Reitz) microfacet distribution with Smith masking and
// visible-normal sampling (Heitz 2018), in the z-up local shading frame.
#pragma once

#include "render/math.h"

namespace mstamp::render {

/// GGX with roughness parameter `alpha` (glTF: alpha = roughness²). Directions are local, z up.
class Ggx {
public:
    explicit Ggx(float alpha) : m_alpha(alpha) {}
    float alpha() const { return m_alpha; }

    /// Normal distribution D(wm); integrates to 1 against cos θm over the hemisphere.
    float d(const vec3& wm) const {
        const float c2 = wm.z * wm.z;
        const float a2 = m_alpha * m_alpha;
        const float k = c2 * (a2 - 1.0f) + 1.0f;
        return a2 / (kPi * k * k);
    }
    /// Smith Λ(w).
    float lambda(const vec3& w) const {
        const float c2 = w.z * w.z;
        const float s2 = std::max(0.0f, 1.0f - c2);
        if (c2 == 0) return 1e30f;
        return (std::sqrt(1.0f + m_alpha * m_alpha * s2 / c2) - 1.0f) * 0.5f;
    }
    float g1(const vec3& w) const { return 1.0f / (1.0f + lambda(w)); }
    /// Height-correlated masking-shadowing G2(wo, wi).
    float g(const vec3& wo, const vec3& wi) const { return 1.0f / (1.0f + lambda(wo) + lambda(wi)); }
    /// Density of visible normals seen from `w`: G1(w) max(0, w·wm) D(wm) / |cos θ_w|.
    float d_visible(const vec3& w, const vec3& wm) const {
        return g1(w) / std::abs(w.z) * d(wm) * std::abs(glm::dot(w, wm));
    }
    /// Samples a visible normal from `w` (w may lie below the surface; it is mirrored).
    vec3 sample_visible(vec3 w, const vec2& u) const {
        if (w.z < 0) w = -w;
        const vec3 wh = glm::normalize(vec3(m_alpha * w.x, m_alpha * w.y, w.z));
        const vec3 t1 = wh.z < 0.99999f ? glm::normalize(glm::cross(vec3(0, 0, 1), wh)) : vec3(1, 0, 0);
        const vec3 t2 = glm::cross(wh, t1);
        // Uniform disk, polar mapping, warped towards the visible half.
        const float r = std::sqrt(u.x);
        const float phi = 2.0f * kPi * u.y;
        float px = r * std::cos(phi), py = r * std::sin(phi);
        const float h = std::sqrt(1.0f - px * px);
        py = (1.0f - (1.0f + wh.z) * 0.5f) * h + (1.0f + wh.z) * 0.5f * py;
        const float pz = safe_sqrt(1.0f - px * px - py * py);
        const vec3 nh = px * t1 + py * t2 + pz * wh;
        return glm::normalize(vec3(m_alpha * nh.x, m_alpha * nh.y, std::max(1e-6f, nh.z)));
    }

private:
    float m_alpha;
};

/// Unpolarised Fresnel reflectance of a dielectric interface with relative index `eta`
/// (inside over outside) for a direction with cosine `cos_i` to the outward normal.
inline float fresnel_dielectric(float cos_i, float eta) {
    cos_i = std::clamp(cos_i, -1.0f, 1.0f);
    if (cos_i < 0) {
        eta = 1.0f / eta;
        cos_i = -cos_i;
    }
    const float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1.0f) return 1.0f;
    const float cos_t = safe_sqrt(1.0f - sin2_t);
    const float r_par = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    const float r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    return 0.5f * (r_par * r_par + r_perp * r_perp);
}

/// Schlick's Fresnel approximation with normal-incidence reflectance `f0`.
inline vec3 fresnel_schlick(const vec3& f0, float cos_theta) {
    const float m = std::clamp(1.0f - cos_theta, 0.0f, 1.0f);
    const float m5 = (m * m) * (m * m) * m;
    return f0 + (vec3(1.0f) - f0) * m5;
}

/// Refracts `wi` about normal `n` (same side as wi or not); eta = inside / outside. Returns
/// false on total internal reflection; `etap` receives the relative index actually used.
inline bool refract(const vec3& wi, vec3 n, float eta, float& etap, vec3& wt) {
    float cos_i = glm::dot(n, wi);
    if (cos_i < 0) {
        eta = 1.0f / eta;
        cos_i = -cos_i;
        n = -n;
    }
    const float sin2_t = std::max(0.0f, 1.0f - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1.0f) return false;
    const float cos_t = safe_sqrt(1.0f - sin2_t);
    wt = -wi / eta + (cos_i / eta - cos_t) * n;
    etap = eta;
    return true;
}

inline vec3 reflect(const vec3& wo, const vec3& n) { return -wo + 2.0f * glm::dot(wo, n) * n; }

}  // namespace mstamp::render
