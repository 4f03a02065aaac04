// Emissive-triangle lights: triangle chosen by power, point uniform on it at the ray's time.
#include "render/light.h"

#include "render/material.h"

namespace mstamp::render {

AreaLights::AreaLights(std::vector<EmissiveTriangle> triangles,
                       std::vector<std::pair<TrsTransform, TrsTransform>> motions)
    : m_triangles(std::move(triangles)), m_motions(std::move(motions)) {
    if (m_triangles.empty()) return;
    std::vector<float> weights;
    weights.reserve(m_triangles.size());
    for (const EmissiveTriangle& t : m_triangles) {
        const vec2 uv = (t.uv0 + t.uv1 + t.uv2) / 3.0f;
        weights.push_back(t.area * t.opacity * std::max(1e-6f, luminance(t.material->emission(uv))));
    }
    m_distribution = Distribution1D(std::move(weights));
}

AreaLights::Placed AreaLights::place(const EmissiveTriangle& t, float time) const {
    Placed out{t.p0, t.p1, t.p2, t.normal, t.area};
    if (!t.deforms && t.motion < 0) return out;
    if (t.deforms) {
        out.p0 = (1.0f - time) * t.p0 + time * t.c0;
        out.p1 = (1.0f - time) * t.p1 + time * t.c1;
        out.p2 = (1.0f - time) * t.p2 + time * t.c2;
    }
    if (t.motion >= 0) {
        const auto& [open, close] = m_motions[size_t(t.motion)];
        const glm::mat4 m = interpolate_trs(open, close, time);
        out.p0 = vec3(m * glm::vec4(out.p0, 1.0f));
        out.p1 = vec3(m * glm::vec4(out.p1, 1.0f));
        out.p2 = vec3(m * glm::vec4(out.p2, 1.0f));
    }
    const vec3 c = glm::cross(out.p1 - out.p0, out.p2 - out.p0);
    const float len = glm::length(c);
    out.area = 0.5f * len;
    out.normal = len > 0 ? t.side * c / len : t.normal;
    return out;
}

bool AreaLights::sample(const vec3& p, float time, float u_select, const vec2& u, LightSample& out) const {
    if (m_triangles.empty()) return false;
    float p_select;
    const size_t i = m_distribution.sample_discrete(u_select, p_select);
    const EmissiveTriangle& t = m_triangles[i];
    const Placed w = place(t, time);
    if (!(w.area > 0)) return false;
    const vec2 b = sample_uniform_triangle(u);
    const float b2 = 1.0f - b.x - b.y;
    const vec3 x = b.x * w.p0 + b.y * w.p1 + b2 * w.p2;
    const vec3 d = x - p;
    const float dist2 = glm::dot(d, d);
    if (dist2 <= 0) return false;
    const float dist = std::sqrt(dist2);
    out.wi = d / dist;
    const float cos_light = -glm::dot(out.wi, w.normal);
    if (cos_light <= 0) return false;
    const vec2 uv = b.x * t.uv0 + b.y * t.uv1 + b2 * t.uv2;
    // A partly transparent emitter is seen (and sends its light) only where a ray stops on it.
    out.radiance = t.material->emission(uv) * (t.material->opacity(uv) * t.opacity);
    out.pdf = p_select / w.area * dist2 / cos_light;
    out.distance = dist;
    out.is_delta = false;
    return out.pdf > 0 && std::isfinite(out.pdf);
}

float AreaLights::pdf(size_t index, const vec3& p, const vec3& x, float time) const {
    const EmissiveTriangle& t = m_triangles[index];
    const Placed w = place(t, time);
    const vec3 d = x - p;
    const float dist2 = glm::dot(d, d);
    const float cos_light = -glm::dot(d, w.normal) / std::sqrt(dist2);
    if (cos_light <= 0 || !(w.area > 0)) return 0;
    return m_distribution.discrete_probability(index) / w.area * dist2 / cos_light;
}

}  // namespace mstamp::render
