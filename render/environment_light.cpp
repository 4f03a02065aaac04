// The environment: constant colour, sky gradient or lat-long image, importance sampled.
#include "render/light.h"

#include <glm/vec4.hpp>

#include "core/error.h"

namespace mstamp::render {

namespace {
constexpr int kSkyGridWidth = 64;
constexpr int kSkyGridHeight = 32;
}  // namespace

vec2 EnvironmentLight::direction_to_uv(const vec3& d) {
    const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
    const float phi = std::atan2(d.z, d.x);
    return vec2((phi + kPi) / (2.0f * kPi), theta / kPi);
}

vec3 EnvironmentLight::uv_to_direction(const vec2& uv) {
    const float phi = 2.0f * kPi * uv.x - kPi;
    const float theta = kPi * uv.y;
    const float s = std::sin(theta);
    return vec3(s * std::cos(phi), std::cos(theta), s * std::sin(phi));
}

EnvironmentLight::EnvironmentLight(const EnvironmentDesc& desc, const std::string& where) : m_desc(desc) {
    if (!is_finite(desc.color) || !std::isfinite(desc.intensity) || desc.intensity < 0)
        throw Error(where, "colour and intensity must be finite and >= 0");
    using Type = EnvironmentDesc::Type;
    if (desc.type == Type::Map) {
        if (desc.path.empty()) throw Error(where + "/path", "a map environment needs an image path");
        try {
            m_map = std::make_unique<Texture>(desc.path, true);
        } catch (const Error& e) {
            rethrow_with_context(e, where + "/path");
        }
    }
    if (desc.type == Type::Map || desc.type == Type::Sky) {
        const int w = m_map ? m_map->width() : kSkyGridWidth;
        const int h = m_map ? m_map->height() : kSkyGridHeight;
        std::vector<float> weights(size_t(w) * size_t(h));
        for (int y = 0; y < h; ++y) {
            const float sin_theta = std::sin(kPi * (float(y) + 0.5f) / float(h));
            for (int x = 0; x < w; ++x) {
                const vec2 uv((float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h));
                float lum;
                if (m_map) {
                    // The bilinear lookup reaches the neighbours, so take the cell's brightest.
                    lum = 0;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx) {
                            const int xx = (x + dx + w) % w, yy = std::clamp(y + dy, 0, h - 1);
                            lum = std::max(lum, luminance(vec3(m_map->texels()[size_t(yy) * size_t(w) + size_t(xx)])));
                        }
                } else {
                    lum = luminance(sky(uv_to_direction(uv)));
                }
                weights[size_t(y) * size_t(w) + size_t(x)] = lum * sin_theta;
            }
        }
        m_distribution = Distribution2D(weights, w, h);
    }
}

float EnvironmentLight::rotation_u() const { return m_desc.rotation_degrees / 360.0f; }

vec3 EnvironmentLight::sky(const vec3& d) const {
    if (d.y >= 0) {
        const float t = std::sqrt(d.y);
        return m_desc.horizon + (m_desc.zenith - m_desc.horizon) * t;
    }
    const float t = std::min(1.0f, -d.y * 8.0f);
    return m_desc.horizon + (m_desc.ground - m_desc.horizon) * t;
}

vec3 EnvironmentLight::radiance(const vec3& dir) const {
    switch (m_desc.type) {
        case EnvironmentDesc::Type::None: return vec3(0.0f);
        case EnvironmentDesc::Type::Constant: return m_desc.color * m_desc.intensity;
        case EnvironmentDesc::Type::Sky: return sky(dir) * m_desc.intensity;
        case EnvironmentDesc::Type::Map: {
            vec2 uv = direction_to_uv(dir);
            uv.x -= rotation_u();
            return vec3(m_map->lookup(uv, /*clamp_v=*/true)) * m_desc.color * m_desc.intensity;
        }
    }
    return vec3(0.0f);
}

bool EnvironmentLight::sample(const vec2& u, LightSample& out) const {
    using Type = EnvironmentDesc::Type;
    if (m_desc.type == Type::None) return false;
    out.is_delta = false;
    out.distance = std::numeric_limits<float>::infinity();
    if (m_desc.type == Type::Constant) {
        out.wi = sample_uniform_sphere(u);
        out.pdf = 1.0f / (4.0f * kPi);
        out.radiance = radiance(out.wi);
        return true;
    }
    float pdf_uv;
    vec2 uv = m_distribution.sample(u, pdf_uv);
    const float sin_theta = std::sin(kPi * uv.y);
    if (pdf_uv <= 0 || sin_theta <= 0) return false;
    if (m_desc.type == Type::Map) uv.x += rotation_u();
    out.wi = uv_to_direction(uv);
    out.pdf = pdf_uv / (2.0f * kPi * kPi * sin_theta);
    out.radiance = radiance(out.wi);
    return true;
}

float EnvironmentLight::pdf(const vec3& dir) const {
    using Type = EnvironmentDesc::Type;
    if (m_desc.type == Type::None) return 0;
    if (m_desc.type == Type::Constant) return 1.0f / (4.0f * kPi);
    vec2 uv = direction_to_uv(dir);
    if (m_desc.type == Type::Map) uv.x -= rotation_u();
    uv.x -= std::floor(uv.x);
    const float sin_theta = std::sin(kPi * uv.y);
    if (sin_theta <= 0) return 0;
    return m_distribution.density(uv) / (2.0f * kPi * kPi * sin_theta);
}

}  // namespace mstamp::render
