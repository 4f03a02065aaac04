// A distant light with an angular size, sampled uniformly inside its cone.
#include "render/light.h"

#include "core/error.h"

namespace mstamp::render {

SunLight::SunLight(const SunDesc& desc, const std::string& where) {
    if (!is_finite(desc.direction) || glm::length(desc.direction) == 0)
        throw Error(where + "/direction", "must be a finite non-zero vector");
    if (!std::isfinite(desc.irradiance) || desc.irradiance < 0)
        throw Error(where + "/irradiance", "must be finite and >= 0");
    if (!is_finite(desc.color) || std::min(desc.color.x, std::min(desc.color.y, desc.color.z)) < 0)
        throw Error(where + "/color", "must be finite and >= 0");
    if (!(desc.angular_diameter_degrees >= 0 && desc.angular_diameter_degrees < 90))
        throw Error(where + "/angular_diameter", "must be in [0, 90) degrees");
    m_to_sun = -glm::normalize(desc.direction);
    m_frame = ShadingFrame(m_to_sun);
    const float half = desc.angular_diameter_degrees * kPi / 360.0f;
    m_cos_max = half > 0 ? std::cos(half) : 1.0f;
    m_irradiance = desc.color * desc.irradiance;
    // A uniform disk of angular radius α gives irradiance L π sin²α at normal incidence.
    const float sin2 = 1.0f - m_cos_max * m_cos_max;
    m_radiance = half > 0 ? m_irradiance / (kPi * sin2) : vec3(0.0f);
}

bool SunLight::sample(const vec2& u, LightSample& out) const {
    if (is_delta()) {
        out.wi = m_to_sun;
        out.radiance = m_irradiance;
        out.pdf = 1;
        out.is_delta = true;
    } else {
        out.wi = m_frame.to_world(sample_uniform_cone(u, m_cos_max));
        out.radiance = m_radiance;
        out.pdf = 1.0f / (2.0f * kPi * (1.0f - m_cos_max));
        out.is_delta = false;
    }
    out.distance = std::numeric_limits<float>::infinity();
    return true;
}

vec3 SunLight::radiance(const vec3& dir) const {
    if (is_delta() || glm::dot(dir, m_to_sun) < m_cos_max) return vec3(0.0f);
    return m_radiance;
}

float SunLight::pdf(const vec3& dir) const {
    if (is_delta() || glm::dot(dir, m_to_sun) < m_cos_max) return 0;
    return 1.0f / (2.0f * kPi * (1.0f - m_cos_max));
}

}  // namespace mstamp::render
