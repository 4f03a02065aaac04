// Lookdev turntables: one brush on a ground disc under a studio rig and a sky, the camera
// circling it, optionally playing one of its clips.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/frame.h"
#include "render/scene.h"
#include "render/scene_desc.h"
#include "render/shot_frame.h"
#include "stamps/brush.h"

namespace mstamp::render {

/// How a turntable is shot. Defaults are those of `mstamp turntable`.
struct TurntableOptions {
    int frames = 48;                ///< camera positions over one full circle (> 0)
    int clip = -1;                  ///< clip index to play, -1 for the rest pose
    double fps = 24;                ///< clip time advances 1/fps per frame, looping over the clip
    int width = 480;
    int height = 270;
    int samples = 32;               ///< per pixel
    uint32_t seed = 1;
    float fov_degrees = 30;         ///< vertical field of view
    float elevation_degrees = 12;   ///< camera above the horizontal through the asset's centre
    /// The asset's bounding sphere, times this, just fits the narrower side of the frame.
    float margin = 1.05f;
};

/// A turntable of one brush. The asset stands on the ground (world y = 0 at its lowest point
/// over the frames played) with the centre of its bounds on the world y axis; the camera
/// circles that axis looking at the centre, starting in front of the asset (its brush forward
/// axis) and turning counter-clockwise seen from above. The light rig is three one-sided
/// emissive softboxes placed relative to the camera (key front-left high, fill front-right low,
/// rim behind high), so every side of the asset is seen under the same light; a sky
/// environment adds ambient light. Everything is scaled from the asset's bounding sphere, so
/// any asset size frames the same. The asset is stamp 0 (stamp_id, cluster_id and brush id 0);
/// ground and lights carry no stamp id.
class Turntable {
public:
    /// Poses `brush` (not owned; must outlive the turntable) at every frame's clip time to find
    /// the bounds. Throws mstamp::Error located at `where` for options out of range (frames,
    /// resolution, samples, fps, field of view, elevation, margin, clip index) and naming the
    /// brush when it has no vertices or a zero extent.
    Turntable(const stamps::Brush& brush, const TurntableOptions& options, const std::string& where = "turntable");
    ~Turntable();
    Turntable(const Turntable&) = delete;
    Turntable& operator=(const Turntable&) = delete;

    const TurntableOptions& options() const { return m_options; }
    const stamps::Brush& brush() const { return *m_brush; }

    /// The asset's bounds in brush space: the union over the poses of every frame.
    const core::Bounds& bounds() const { return m_bounds; }
    /// Radius of the bounding sphere of `bounds()` (half its diagonal), brush units.
    float radius() const { return m_radius; }
    /// Distance from the camera to the asset's centre.
    float camera_distance() const { return m_distance; }

    /// Clip time (seconds, in [0, clip duration)) shown on frame `frame` (0-based); 0 without a clip.
    double clip_time(int frame) const;
    /// The camera of frame `frame`.
    CameraDesc camera(int frame) const;
    /// The asset's stamp on frame `frame`: brush 0, the clip at clip_time(frame), placed on the ground.
    StampPlacement stamp(int frame) const;
    /// Frame `frame` without the asset and the ground: camera, light rig, sky and settings
    /// (settings.frame is frame + 1).
    SceneDesc frame_desc(int frame) const;
    /// The static set: the ground disc, centred under the asset, 80 bounding radii across.
    const SetDesc& set() const { return m_set; }

    /// The scene of frame `frame`, built by the turntable's own ShotAssembler (the asset's
    /// poses are kept across frames). One thread at a time; the turntable must outlive it.
    std::unique_ptr<Scene> scene(int frame, ShotFrameStats* stats = nullptr);

private:
    void check_frame(int frame) const;

    const stamps::Brush* m_brush;
    TurntableOptions m_options;
    std::string m_where;
    double m_clip_duration = 0;
    core::Bounds m_bounds;
    glm::vec3 m_center{0.0f};  // centre of the bounds, brush space
    float m_radius = 0;
    float m_distance = 0;
    float m_start_azimuth = 0;  // radians about +y, 0 looking from +z
    SetDesc m_set;
    std::unique_ptr<ShotAssembler> m_shot;
};

}  // namespace mstamp::render
