// Lookdev turntables: framing from the asset's bounds, the ground disc, the softbox rig, the orbit.
#include "render/turntable.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "core/io/gltf_pose.h"

namespace mstamp::render {

namespace {

constexpr float kDegrees = kPi / 180.0f;
constexpr int kGroundSegments = 96;
constexpr float kGroundRadii = 40.0f;  // ground disc radius, in bounding radii: its edge is near the horizon

/// A softbox of the rig: where it sits relative to the camera's side of the asset, its size
/// and the irradiance it gives at the asset's centre.
struct Softbox {
    const char* name;
    float azimuth_degrees;    ///< from the camera direction, positive to the camera's right
    float elevation_degrees;  ///< above the horizontal through the asset's centre
    float side_radii;         ///< side of the square, in bounding radii
    float irradiance;         ///< W m⁻² at the centre, facing the box
    glm::vec3 color;
};

constexpr float kSoftboxDistanceRadii = 4.0f;

// Key warm and strong from the front left, fill cool and soft from the front right, rim from
// behind and above for the silhouette; the sky adds about 1 W m⁻² from above.
const Softbox kRig[] = {
    {"key", -45.0f, 40.0f, 2.0f, 3.0f, {1.0f, 0.94f, 0.86f}},
    {"fill", 60.0f, 12.0f, 3.0f, 0.9f, {0.86f, 0.92f, 1.0f}},
    {"rim", 180.0f, 50.0f, 2.0f, 2.5f, {1.0f, 1.0f, 1.0f}},
};

void check(bool ok, const std::string& where, const std::string& message) {
    if (!ok) throw Error(where, message);
}

MaterialDesc lambert(const std::string& name, const glm::vec3& color) {
    MaterialDesc m;
    m.name = name;
    m.base_color = color;
    return m;
}

// A square of side `side` centred at `center` whose front (emitting) side faces along `normal`.
MeshDesc square(const std::string& name, const glm::vec3& center, const glm::vec3& normal, float side, int material) {
    const glm::vec3 helper = std::abs(normal.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 u = glm::normalize(glm::cross(helper, normal)) * (0.5f * side);
    const glm::vec3 v = glm::cross(normal, u);  // |v| = |u|; u × v points along normal
    MeshDesc m;
    m.name = name;
    m.material = material;
    m.positions = {center - u - v, center + u - v, center + u + v, center - u + v};
    m.normals.assign(4, normal);
    m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

// A disc in the y = 0 plane facing +y, as a fan around its centre.
MeshDesc ground_disc(float radius) {
    MeshDesc m;
    m.name = "ground";
    m.material = 0;
    m.positions.push_back({0, 0, 0});
    m.uvs.push_back({0.5f, 0.5f});
    for (int i = 0; i < kGroundSegments; ++i) {
        const float a = 2.0f * kPi * float(i) / float(kGroundSegments);
        m.positions.push_back({radius * std::cos(a), 0, radius * std::sin(a)});
        m.uvs.push_back({0.5f + 0.5f * std::cos(a), 0.5f + 0.5f * std::sin(a)});
    }
    m.normals.assign(m.positions.size(), glm::vec3(0, 1, 0));
    for (int i = 0; i < kGroundSegments; ++i) {
        const unsigned a = unsigned(i) + 1, b = unsigned((i + 1) % kGroundSegments) + 1;
        m.triangles.push_back({0, b, a});  // (b - 0) × (a - 0) points up for increasing angles
    }
    return m;
}

}  // namespace

Turntable::Turntable(const stamps::Brush& brush, const TurntableOptions& options, const std::string& where)
    : m_brush(&brush), m_options(options), m_where(where) {
    const TurntableOptions& o = m_options;
    check(o.frames >= 1, where + ": frames", "must be >= 1, got " + std::to_string(o.frames));
    check(o.width >= 1 && o.height >= 1, where + ": resolution",
          "must be at least 1x1, got " + std::to_string(o.width) + "x" + std::to_string(o.height));
    check(o.samples >= 1, where + ": samples", "must be >= 1, got " + std::to_string(o.samples));
    check(std::isfinite(o.fps) && o.fps > 0, where + ": fps", "must be > 0, got " + std::to_string(o.fps));
    check(o.fov_degrees > 0 && o.fov_degrees < 170, where + ": fov",
          "must be in (0, 170) degrees, got " + std::to_string(o.fov_degrees));
    check(o.elevation_degrees > -80 && o.elevation_degrees < 80, where + ": elevation",
          "must be in (-80, 80) degrees, got " + std::to_string(o.elevation_degrees));
    check(o.margin >= 1 && std::isfinite(o.margin), where + ": margin", "must be >= 1, got " + std::to_string(o.margin));
    const std::vector<stamps::ClipInfo> clips = brush.clips();
    check(o.clip >= -1 && o.clip < int(clips.size()), where + ": clip",
          "clip " + std::to_string(o.clip) + " does not exist in " + brush.name() + " (" +
              std::to_string(clips.size()) + " clips)");
    if (o.clip >= 0) m_clip_duration = clips[size_t(o.clip)].duration_seconds;

    // The union of the poses the frames show (each distinct pose once).
    const core::Playback clamped{core::PlayMode::Once, 0.0};
    std::vector<stamps::PoseKey> seen;
    for (int f = 0; f < o.frames; ++f) {
        const stamps::PoseKey key = brush.key(o.clip, clip_time(f), clamped);
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
        seen.push_back(key);
        const core::Mesh mesh = brush.pose(key);
        for (const glm::vec3& p : mesh.positions) m_bounds.extend(p);
    }
    check(!m_bounds.is_empty, brush.name(), "has no vertices to put on a turntable");
    m_center = 0.5f * (m_bounds.min + m_bounds.max);
    m_radius = 0.5f * glm::length(m_bounds.max - m_bounds.min);
    check(m_radius > 0 && std::isfinite(m_radius), brush.name(),
          "has a zero or non-finite extent (bounding radius " + std::to_string(m_radius) + ")");

    // The sphere must fit both the vertical and the horizontal field.
    const float aspect = float(o.width) / float(o.height);
    const float half_v = 0.5f * o.fov_degrees * kDegrees;
    const float half_h = std::atan(std::tan(half_v) * aspect);
    m_distance = o.margin * m_radius / std::sin(std::min(half_v, half_h));

    const glm::vec3 forward = brush.frame().forward;
    const float flat = std::hypot(forward.x, forward.z);
    m_start_azimuth = flat > 1e-3f ? std::atan2(forward.x, forward.z) : 0.0f;

    m_set.materials = {lambert("ground", glm::vec3(0.42f, 0.41f, 0.40f))};
    m_set.meshes = {ground_disc(kGroundRadii * m_radius)};
    m_shot = std::make_unique<ShotAssembler>(std::vector<const stamps::Brush*>{m_brush}, m_set,
                                             lambert("default", glm::vec3(0.7f)));
}

Turntable::~Turntable() = default;

void Turntable::check_frame(int frame) const {
    check(frame >= 0 && frame < m_options.frames, m_where,
          "frame " + std::to_string(frame) + " is outside 0.." + std::to_string(m_options.frames - 1));
}

double Turntable::clip_time(int frame) const {
    if (m_options.clip < 0 || !(m_clip_duration > 0)) return 0.0;
    const double t = std::fmod(double(frame) / m_options.fps, m_clip_duration);
    return t < 0 ? t + m_clip_duration : t;
}

CameraDesc Turntable::camera(int frame) const {
    check_frame(frame);
    const float azimuth = m_start_azimuth + 2.0f * kPi * float(frame) / float(m_options.frames);
    const float elevation = m_options.elevation_degrees * kDegrees;
    const glm::vec3 target(0.0f, m_center.y - m_bounds.min.y, 0.0f);
    const glm::vec3 dir(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                        std::cos(azimuth) * std::cos(elevation));
    CameraDesc c;
    c.position = target + m_distance * dir;
    c.look_at = target;
    c.up = {0, 1, 0};
    c.fov_degrees = m_options.fov_degrees;
    return c;
}

StampPlacement Turntable::stamp(int frame) const {
    check_frame(frame);
    StampPlacement s;
    s.brush = 0;
    s.clip = m_options.clip;
    s.clip_time_seconds = clip_time(frame);
    s.transform = glm::translate(glm::mat4(1.0f), glm::vec3(-m_center.x, -m_bounds.min.y, -m_center.z));
    s.stamp_id = 0;
    s.cluster_id = 0;
    return s;
}

SceneDesc Turntable::frame_desc(int frame) const {
    const CameraDesc cam = camera(frame);
    SceneDesc d;
    d.camera = cam;
    // The rig turns with the camera: azimuths are measured from the camera's side.
    const glm::vec3 to_camera = glm::normalize(glm::vec3(cam.position.x, 0.0f, cam.position.z));
    const glm::vec3 right = glm::normalize(glm::cross(-to_camera, glm::vec3(0, 1, 0)));
    const float distance = kSoftboxDistanceRadii * m_radius;
    for (const Softbox& box : kRig) {
        const float a = box.azimuth_degrees * kDegrees, e = box.elevation_degrees * kDegrees;
        const glm::vec3 dir = std::cos(e) * (std::cos(a) * to_camera + std::sin(a) * right) +
                              std::sin(e) * glm::vec3(0, 1, 0);
        const float side = box.side_radii * m_radius;
        // A small square of radiance L at distance D gives about L · side² / D² at the centre.
        const float radiance = box.irradiance * (distance * distance) / (side * side);
        MaterialDesc light = lambert(box.name, glm::vec3(0.0f));
        light.emission = box.color * radiance;
        d.meshes.push_back(square(box.name, cam.look_at + distance * dir, -dir, side, int(d.materials.size())));
        d.materials.push_back(light);
    }
    d.environment.type = EnvironmentDesc::Type::Sky;
    d.environment.intensity = 1.0f;
    d.settings.width = m_options.width;
    d.settings.height = m_options.height;
    d.settings.samples = m_options.samples;
    d.settings.seed = m_options.seed;
    d.settings.frame = frame + 1;
    return d;
}

std::unique_ptr<Scene> Turntable::scene(int frame, ShotFrameStats* stats) {
    const StampPlacement s = stamp(frame);
    return m_shot->assemble(frame_desc(frame), std::span<const StampPlacement>(&s, 1),
                            m_where + ": frame " + std::to_string(frame + 1), stats);
}

}  // namespace mstamp::render
