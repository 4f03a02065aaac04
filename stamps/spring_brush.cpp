// Spring geometry: a helix around a (possibly bent) axis, swept by a circular cross-section.
#include "stamps/spring_brush.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace mstamp::stamps {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kHeight = 1.6f;        // rest height of the axis
constexpr float kCoilRadius = 0.3f;    // helix radius around the axis
constexpr float kWireRadius = 0.045f;  // tube radius
constexpr int kRingsPerCoil = 24;
constexpr int kSides = 8;

std::vector<ParamInfo> spring_params() {
    return {{"coils", 5.0, 1.0, 40.0, 0.25},
            {"stretch", 1.0, 0.1, 4.0, 1.0 / 64.0},
            {"bend", 0.0, -kPi, kPi, 1.0 / 64.0},
            {"twist", 0.0, -4 * kPi, 4 * kPi, 1.0 / 64.0},
            {"taper", 0.0, -1.0, 4.0, 1.0 / 64.0},
            {"bend_axis", 0.0, -kPi, kPi, kPi / 32.0}};
}

}  // namespace

SpringBrush::SpringBrush() : Brush("spring", spring_params()) { fit_frame(pose(key(-1, 0.0))); }

core::Mesh SpringBrush::pose_shape(const PoseKey& k) const {
    return build(key_param(k, 0), key_param(k, 1), key_param(k, 2), key_param(k, 3), key_param(k, 4),
                 key_param(k, 5));
}

core::Mesh SpringBrush::build(double coils, double stretch, double bend, double twist, double taper,
                              double bend_axis) {
    const float height = kHeight * float(stretch);
    const float beta = float(bend);
    // The axis: an arc of length `height` turning by `beta` in the XY plane, base at (0,-0.8,0).
    auto axis = [&](float s, glm::vec3& tangent, glm::vec3& side) {
        const float a = beta * s;
        tangent = {std::sin(a), std::cos(a), 0.0f};
        side = {std::cos(a), -std::sin(a), 0.0f};
        glm::vec3 p;
        if (std::abs(beta) < 1e-6f)
            p = {0.0f, height * s, 0.0f};
        else
            p = glm::vec3(1.0f - std::cos(a), std::sin(a), 0.0f) * (height / beta);
        return p + glm::vec3(0.0f, -0.5f * kHeight, 0.0f);
    };
    const float turns = float(2 * kPi * coils + twist);
    // The bend's plane is turned by bend_axis about +Y at the end; the helix phase is advanced
    // by as much, so that the wire itself does not turn with it.
    const float axis_angle = float(bend_axis);
    const float widen = float(taper);
    auto helix = [&](float s, glm::vec3& radial) {
        glm::vec3 t, side;
        const glm::vec3 a = axis(s, t, side);
        const float th = turns * s + axis_angle;
        radial = std::cos(th) * side + std::sin(th) * glm::vec3(0.0f, 0.0f, 1.0f);
        return a + kCoilRadius * (1.0f + widen * s) * radial;
    };
    const int rings = std::max(2, int(std::ceil(coils * kRingsPerCoil)) + 1);
    core::Mesh m;
    m.positions.reserve(size_t(rings) * kSides + 2);
    for (int r = 0; r < rings; ++r) {
        const float s = float(r) / float(rings - 1);
        glm::vec3 radial;
        const glm::vec3 c = helix(s, radial);
        // Tangent of the helix by central differences; the ring's frame keeps its first axis
        // on the coil's radial direction so the tube never twists on itself.
        const float ds = 1e-3f;
        glm::vec3 unused;
        glm::vec3 t = helix(std::min(1.0f, s + ds), unused) - helix(std::max(0.0f, s - ds), unused);
        t = glm::normalize(t);
        const glm::vec3 u = glm::normalize(radial - glm::dot(radial, t) * t);
        const glm::vec3 v = glm::cross(t, u);
        for (int k = 0; k < kSides; ++k) {
            const float phi = float(2 * kPi * k / kSides);
            const glm::vec3 n = std::cos(phi) * u + std::sin(phi) * v;
            m.positions.push_back(c + kWireRadius * n);
            m.normals.push_back(n);
        }
    }
    for (int r = 0; r + 1 < rings; ++r)
        for (int k = 0; k < kSides; ++k) {
            const uint32_t a = uint32_t(r * kSides + k),
                           b = uint32_t(r * kSides + (k + 1) % kSides);
            const uint32_t c = a + kSides, d = b + kSides;
            m.triangles.push_back({a, b, d});
            m.triangles.push_back({a, d, c});
        }
    // End caps: a centre vertex fanned to each end ring.
    for (int end = 0; end < 2; ++end) {
        const int ring = end == 0 ? 0 : rings - 1;
        glm::vec3 centre(0.0f);
        for (int k = 0; k < kSides; ++k) centre += m.positions[size_t(ring * kSides + k)];
        centre /= float(kSides);
        const glm::vec3 outward =
            glm::normalize(end == 0 ? m.positions[0] - m.positions[kSides]
                                    : m.positions[size_t(ring * kSides)] -
                                          m.positions[size_t((ring - 1) * kSides)]);
        const uint32_t ci = uint32_t(m.positions.size());
        m.positions.push_back(centre);
        m.normals.push_back(outward);
        for (int k = 0; k < kSides; ++k) {
            const uint32_t a = uint32_t(ring * kSides + k),
                           b = uint32_t(ring * kSides + (k + 1) % kSides);
            m.triangles.push_back(end == 0 ? glm::uvec3(ci, b, a) : glm::uvec3(ci, a, b));
        }
    }
    m.parts.push_back({0, uint32_t(m.triangles.size()), -1});
    if (axis_angle != 0.0f) {
        // Right-handed about +Y: +X goes to (cos a, 0, -sin a).
        const float c = std::cos(axis_angle), s = std::sin(axis_angle);
        auto turn = [&](glm::vec3& v) { v = {c * v.x + s * v.z, v.y, -s * v.x + c * v.z}; };
        for (glm::vec3& p : m.positions) turn(p);
        for (glm::vec3& n : m.normals) turn(n);
    }
    return m;
}

}  // namespace mstamp::stamps
