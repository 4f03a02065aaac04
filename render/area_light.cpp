// Emissive-triangle lights: triangle chosen by power, point uniform on it.
#include "render/light.h"
#include "render/material.h"

namespace mstamp::render {

AreaLights::AreaLights(std::vector<EmissiveTriangle> triangles) : m_triangles(std::move(triangles)) {
    if (m_triangles.empty()) return;
    std::vector<float> weights;
    weights.reserve(m_triangles.size());
    for (const EmissiveTriangle& t : m_triangles) {
        const vec2 uv = (t.uv0 + t.uv1 + t.uv2) / 3.0f;
        weights.push_back(t.area * std::max(1e-6f, luminance(t.material->emission(uv))));
    }
    m_distribution = Distribution1D(std::move(weights));
}

bool AreaLights::sample(const vec3& p, float u_select, const vec2& u, LightSample& out) const {
    if (m_triangles.empty()) return false;
    float p_select;
    const size_t i = m_distribution.sample_discrete(u_select, p_select);
    const EmissiveTriangle& t = m_triangles[i];
    const vec2 b = sample_uniform_triangle(u);
    const float b2 = 1.0f - b.x - b.y;
    const vec3 x = b.x * t.p0 + b.y * t.p1 + b2 * t.p2;
    const vec3 d = x - p;
    const float dist2 = glm::dot(d, d);
    if (dist2 <= 0) return false;
    const float dist = std::sqrt(dist2);
    out.wi = d / dist;
    const float cos_light = -glm::dot(out.wi, t.normal);
    if (cos_light <= 0) return false;
    out.radiance = t.material->emission(b.x * t.uv0 + b.y * t.uv1 + b2 * t.uv2);
    out.pdf = p_select / t.area * dist2 / cos_light;
    out.distance = dist;
    out.is_delta = false;
    return out.pdf > 0 && std::isfinite(out.pdf);
}

float AreaLights::pdf(size_t index, const vec3& p, const vec3& x) const {
    const EmissiveTriangle& t = m_triangles[index];
    const vec3 d = x - p;
    const float dist2 = glm::dot(d, d);
    const float cos_light = -glm::dot(d, t.normal) / std::sqrt(dist2);
    if (cos_light <= 0) return 0;
    return m_distribution.discrete_probability(index) / t.area * dist2 / cos_light;
}

}  // namespace mstamp::render
