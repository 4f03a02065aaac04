// Pinhole/thin-lens ray generation and keyframe interpolation.
#include "render/camera.h"

#include <string>

#include "core/error.h"

namespace mstamp::render {

namespace {
std::string str(const vec3& v) {
    return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}
}  // namespace

Camera::Camera(const CameraDesc& d, int width, int height, const std::string& where)
    : m_position(d.position), m_width(width), m_height(height), m_aperture(d.aperture_radius) {
    if (width <= 0 || height <= 0)
        throw Error(where, "resolution must be positive, got " + std::to_string(width) + "x" +
                               std::to_string(height));
    if (!is_finite(d.position) || !is_finite(d.look_at) || !is_finite(d.up) ||
        !std::isfinite(d.fov_degrees) || !std::isfinite(d.aperture_radius) ||
        !std::isfinite(d.focus_distance))
        throw Error(where, "position, look_at, up, fov and lens must be finite numbers");
    if (!(d.fov_degrees > 0 && d.fov_degrees < 180))
        throw Error(where, "fov must be in (0, 180) degrees, got " + std::to_string(d.fov_degrees));
    if (d.aperture_radius < 0 || d.focus_distance < 0)
        throw Error(where, "aperture_radius and focus_distance must be >= 0");
    const vec3 view = d.look_at - d.position;
    const float distance = glm::length(view);
    if (!(distance > 0)) throw Error(where, "look_at " + str(d.look_at) + " equals position");
    m_forward = view / distance;
    const vec3 right = glm::cross(m_forward, d.up);
    if (glm::length(d.up) == 0 || glm::length(right) < 1e-6f * glm::length(d.up))
        throw Error(where, "up " + str(d.up) + " is parallel to the view direction " + str(m_forward));
    m_right = glm::normalize(right);
    m_up = glm::cross(m_right, m_forward);
    m_tan_half_fov = std::tan(d.fov_degrees * kPi / 360.0f);
    m_aspect = float(width) / float(height);
    m_focus = d.focus_distance > 0 ? d.focus_distance : distance;
}

CameraRay Camera::generate_ray(const vec2& raster, const vec2& lens) const {
    const float sx = (2.0f * raster.x / float(m_width) - 1.0f) * m_tan_half_fov * m_aspect;
    const float sy = (1.0f - 2.0f * raster.y / float(m_height)) * m_tan_half_fov;
    const vec3 dir = glm::normalize(m_forward + sx * m_right + sy * m_up);
    if (m_aperture <= 0) return {m_position, dir};
    // Thin lens: all rays through this pixel meet on the plane at m_focus along the view axis.
    const vec3 focus_point = m_position + dir * (m_focus / glm::dot(dir, m_forward));
    const vec2 disk = sample_concentric_disk(lens) * m_aperture;
    const vec3 origin = m_position + disk.x * m_right + disk.y * m_up;
    return {origin, glm::normalize(focus_point - origin)};
}

CameraAnimation::CameraAnimation(std::vector<CameraKey> keys, const std::string& where)
    : m_keys(std::move(keys)) {
    if (m_keys.empty()) throw Error(where, "a camera animation needs at least one key");
    for (size_t i = 1; i < m_keys.size(); ++i)
        if (!(m_keys[i].time > m_keys[i - 1].time))
            throw Error(where + "/keys/" + std::to_string(i),
                        "key times must increase, got " + std::to_string(m_keys[i].time) +
                            " after " + std::to_string(m_keys[i - 1].time));
}

CameraDesc CameraAnimation::at(double time) const {
    if (time <= m_keys.front().time) return m_keys.front().camera;
    if (time >= m_keys.back().time) return m_keys.back().camera;
    size_t i = 1;
    while (m_keys[i].time < time) ++i;
    const CameraKey& a = m_keys[i - 1];
    const CameraKey& b = m_keys[i];
    const float t = float((time - a.time) / (b.time - a.time));
    auto mix = [t](auto x, auto y) { return x + (y - x) * t; };
    CameraDesc c;
    c.position = mix(a.camera.position, b.camera.position);
    c.look_at = mix(a.camera.look_at, b.camera.look_at);
    c.up = mix(a.camera.up, b.camera.up);
    c.fov_degrees = mix(a.camera.fov_degrees, b.camera.fov_degrees);
    c.aperture_radius = mix(a.camera.aperture_radius, b.camera.aperture_radius);
    c.focus_distance = mix(a.camera.focus_distance, b.camera.focus_distance);
    return c;
}

}  // namespace mstamp::render
