// Perspective camera with optional thin-lens depth of field, and keyframed camera animation.
#pragma once

#include <string>
#include <vector>

#include "render/math.h"

namespace mstamp::render {

/// How a camera is placed; world units, field of view in degrees (vertical).
struct CameraDesc {
    vec3 position{0, 0, 5};
    vec3 look_at{0, 0, 0};
    vec3 up{0, 1, 0};
    float fov_degrees = 40;
    float aperture_radius = 0;  ///< lens radius in world units; 0 is a pinhole
    float focus_distance = 0;   ///< distance to the plane in focus; 0 means |look_at - position|
};

/// A camera ray: origin and unit direction in world space.
struct CameraRay {
    vec3 origin;
    vec3 direction;
};

/// A validated perspective camera for an image of width × height pixels.
class Camera {
public:
    /// Throws mstamp::Error (located at `where`) for a zero view direction, an up vector parallel
    /// to it, a field of view outside (0, 180), a non-positive resolution or NaN values.
    Camera(const CameraDesc& desc, int width, int height, const std::string& where = "camera");

    /// The ray through raster position (x, y) (pixels, y down) with lens sample `lens` in [0,1)².
    CameraRay generate_ray(const vec2& raster, const vec2& lens) const;
    /// Distance along the view axis of world point `p` (the Z AOV).
    float view_depth(const vec3& p) const { return glm::dot(p - m_position, m_forward); }
    const vec3& forward() const { return m_forward; }
    bool has_lens() const { return m_aperture > 0; }

private:
    vec3 m_position, m_forward, m_right, m_up;
    float m_tan_half_fov;
    float m_aspect;
    int m_width, m_height;
    float m_aperture, m_focus;
};

/// One key of a camera animation at `time` (seconds or frames, the caller's unit).
struct CameraKey {
    double time = 0;
    CameraDesc camera;
};

/// Camera keyframes interpolated linearly (position, look-at, up, fov, lens), held at the ends.
class CameraAnimation {
public:
    /// Throws mstamp::Error when there are no keys or their times are not increasing.
    explicit CameraAnimation(std::vector<CameraKey> keys, const std::string& where = "camera");
    CameraDesc at(double time) const;

private:
    std::vector<CameraKey> m_keys;
};

}  // namespace mstamp::render
