// Small vector helpers shared by the renderer: frames, sampling warps, MIS weights and ray
// offsets.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace mstamp::render {

using glm::vec2;
using glm::vec3;

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 1.0f / kPi;

inline float sqr(float x) { return x * x; }
inline float luminance(const vec3& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }
inline float max_component(const vec3& c) { return std::max(c.x, std::max(c.y, c.z)); }
inline float min_component(const vec3& c) { return std::min(c.x, std::min(c.y, c.z)); }
inline bool is_finite(const vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }

/// An orthonormal frame around a unit normal `n`; `to_local` maps world vectors to z-up.
struct ShadingFrame {
    vec3 s, t, n;
    ShadingFrame() = default;
    /// Builds s and t from `n` (Duff et al. 2017, branchless).
    explicit ShadingFrame(const vec3& normal) : n(normal) {
        const float sign = std::copysign(1.0f, n.z);
        const float a = -1.0f / (sign + n.z);
        const float b = n.x * n.y * a;
        s = vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
        t = vec3(b, sign + n.y * n.y * a, -n.y);
    }
    vec3 to_local(const vec3& v) const { return {glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)}; }
    vec3 to_world(const vec3& v) const { return s * v.x + t * v.y + n * v.z; }
};

/// Uniform point on the unit disk, concentric mapping (Shirley–Chiu).
inline vec2 sample_concentric_disk(const vec2& u) {
    const vec2 o = 2.0f * u - vec2(1.0f);
    if (o.x == 0 && o.y == 0) return vec2(0.0f);
    float r, theta;
    if (std::abs(o.x) > std::abs(o.y)) {
        r = o.x;
        theta = (kPi / 4) * (o.y / o.x);
    } else {
        r = o.y;
        theta = kPi / 2 - (kPi / 4) * (o.x / o.y);
    }
    return r * vec2(std::cos(theta), std::sin(theta));
}

/// Cosine-weighted direction on the z-up hemisphere; pdf = cos θ / π.
inline vec3 sample_cosine_hemisphere(const vec2& u) {
    const vec2 d = sample_concentric_disk(u);
    return vec3(d.x, d.y, safe_sqrt(1.0f - d.x * d.x - d.y * d.y));
}

/// Uniform direction on the unit sphere; pdf = 1 / (4π).
inline vec3 sample_uniform_sphere(const vec2& u) {
    const float z = 1.0f - 2.0f * u.x;
    const float r = safe_sqrt(1.0f - z * z);
    const float phi = 2.0f * kPi * u.y;
    return vec3(r * std::cos(phi), r * std::sin(phi), z);
}

/// Uniform direction in the cone of half-angle acos(cos_max) around +z; pdf = 1/(2π(1-cos_max)).
inline vec3 sample_uniform_cone(const vec2& u, float cos_max) {
    const float cos_t = (1.0f - u.x) + u.x * cos_max;
    const float sin_t = safe_sqrt(1.0f - cos_t * cos_t);
    const float phi = 2.0f * kPi * u.y;
    return vec3(std::cos(phi) * sin_t, std::sin(phi) * sin_t, cos_t);
}

/// Uniform barycentrics (b0, b1) on a triangle (Heitz's low-distortion square → triangle map).
inline vec2 sample_uniform_triangle(const vec2& u) {
    float b0, b1;
    if (u.x < u.y) {
        b0 = u.x / 2;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2;
        b0 = u.x - b1;
    }
    return vec2(b0, b1);
}

/// Veach's power heuristic (β = 2) for the strategy with density `f` against one with `g`.
inline float power_heuristic(float f, float g) {
    if (std::isinf(f)) return 1.0f;
    const float f2 = f * f, g2 = g * g;
    return f2 + g2 > 0 ? f2 / (f2 + g2) : 0.0f;
}

/// γ(n) = nε / (1 − nε), ε = 2⁻²⁴: the relative error bound of n chained float operations
/// (Higham; pbrt-v4 §6.8).
inline constexpr float float_error_gamma(int n) {
    constexpr float eps = 0.5f * std::numeric_limits<float>::epsilon();
    return float(n) * eps / (1.0f - float(n) * eps);
}

/// The next float above `v` (finite `v`), without a call to libm's nextafter.
inline float next_float_up(float v) {
    if (v == 0) return std::numeric_limits<float>::denorm_min();
    const uint32_t bits = std::bit_cast<uint32_t>(v);
    return std::bit_cast<float>(v > 0 ? bits + 1 : bits - 1);
}
inline float next_float_down(float v) { return -next_float_up(-v); }

/// A ray origin for leaving a surface point `p` towards `w`: pushed along the geometric normal
/// `n` (either side) just past `error`, the componentwise bound on |p − the true surface
/// point|, then rounded one float further away (pbrt-v4's OffsetRayOrigin). The push is the
/// point's own rounding error, relative to its coordinates: about 4e-4 at 1000 units from the
/// origin, not a fixed fraction of the distance. `kMinRayOffset` keeps a point whose error
/// bound is 0 (a vertex on an axis plane through the origin) off its own surface.
inline constexpr float kMinRayOffset = 1e-6f;
inline vec3 offset_ray_origin(const vec3& p, const vec3& error, const vec3& n, const vec3& w) {
    const float d = std::max(kMinRayOffset, glm::dot(glm::abs(n), error));
    const vec3 offset = glm::dot(w, n) < 0 ? -d * n : d * n;
    vec3 po = p + offset;
    for (int c = 0; c < 3; ++c) {
        if (offset[c] > 0) po[c] = next_float_up(po[c]);
        else if (offset[c] < 0) po[c] = next_float_down(po[c]);
    }
    return po;
}

}  // namespace mstamp::render
