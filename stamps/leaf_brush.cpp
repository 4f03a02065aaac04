// Petal and leaf geometry: an outline swept along the blade, rolled onto a circular arc.
#include "stamps/leaf_brush.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace mstamp::stamps {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kAlong = 24;  // rows from base to tip
constexpr int kAcross = 8;  // columns from edge to edge
constexpr float kLength = 2.0f;

/// Half-width of the blade at v ∈ [0,1] from base to tip.
float half_width(LeafBrush::Shape shape, float v) {
    if (shape == LeafBrush::Shape::Petal) return 0.5f * std::sin(float(kPi) * std::pow(v, 1.6f));
    return 0.35f * std::sin(float(kPi) * v);
}
}  // namespace

LeafBrush::LeafBrush(Shape shape)
    : Brush(shape == Shape::Petal ? "petal" : "leaf",
            {{"curl", 0.0, -2 * kPi, 2 * kPi, 1.0 / 64.0}}),
      m_shape(shape) {
    fit_frame(pose(key(-1, 0.0)));
}

core::Mesh LeafBrush::pose_shape(const PoseKey& k) const { return build(m_shape, key_param(k, 0)); }

core::Mesh LeafBrush::build(Shape shape, double curl) {
    const float k = float(curl) / kLength;  // curvature of the rolled midline
    core::Mesh m;
    for (int i = 0; i <= kAlong; ++i) {
        const float v = float(i) / kAlong;
        const float s = v * kLength;  // arc length from the base
        // The midline point and its normal on the arc; flat when the curl is zero.
        glm::vec3 p, n;
        if (std::abs(k) < 1e-6f) {
            p = {0.0f, 0.0f, s};
            n = {0.0f, 1.0f, 0.0f};
        } else {
            p = {0.0f, (1.0f - std::cos(k * s)) / k, std::sin(k * s) / k};
            n = {0.0f, std::cos(k * s), -std::sin(k * s)};
        }
        p.z -= 0.5f * kLength;
        const float w = half_width(shape, v);
        for (int j = 0; j <= kAcross; ++j) {
            const float x = w * (2.0f * float(j) / kAcross - 1.0f);
            m.positions.push_back(p + glm::vec3(x, 0.0f, 0.0f));
            m.normals.push_back(n);
            m.uvs.push_back({float(j) / kAcross, v});
        }
    }
    const uint32_t row = kAcross + 1;
    for (uint32_t i = 0; i < uint32_t(kAlong); ++i)
        for (uint32_t j = 0; j < uint32_t(kAcross); ++j) {
            const uint32_t a = i * row + j, b = a + 1, c = a + row, d = c + 1;
            // Wound so the face normal is +Y on the flat blade: (c - a) × (b - a) points up.
            m.triangles.push_back({a, c, b});
            m.triangles.push_back({b, c, d});
        }
    m.parts.push_back({0, uint32_t(m.triangles.size()), -1});
    return m;
}

}  // namespace mstamp::stamps
