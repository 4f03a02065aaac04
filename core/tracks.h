// Cluster tracks: the result of space-time clustering (format mstamp.tracks/1).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace mstamp::core {

/// How a cluster's velocity is predicted: the mean of its members' velocities, or the finite
/// difference of its successive centres (starting at zero).
enum class VelocityMode { Points, Cluster };

/// A render camera seen from the clustering: cluster radii in pixels of its image
/// (ClusterParams::screen). One pose per frame from `first_frame` on; frames outside take the
/// nearest pose, so a still camera is one pose.
struct ScreenCamera {
    struct Pose {
        glm::dvec3 position{0.0};
        glm::dvec3 forward{0.0, 0.0, -1.0};  ///< unit view direction
        double fov_degrees = 40.0;           ///< vertical field of view
    };
    int image_height = 1;  ///< pixels
    int first_frame = 0;
    std::vector<Pose> poses;

    /// Depths below this (scene units) count as this: clusters at or behind the camera get a
    /// world radius of practically zero, so points there stay unclustered.
    static constexpr double kMinDepth = 1e-6;

    const Pose& at(int frame) const {
        const long i = std::clamp<long>(long(frame) - first_frame, 0, long(poses.size()) - 1);
        return poses[size_t(i)];
    }
    /// Distance of `p` along the view axis at `frame` (scene units; negative behind).
    double depth(const glm::dvec3& p, int frame) const {
        const Pose& c = at(frame);
        const glm::dvec3 d = p - c.position;
        return d.x * c.forward.x + d.y * c.forward.y + d.z * c.forward.z;
    }
    /// Scene units per pixel at p's depth: depth·2·tan(fov/2) / image_height.
    double world_per_pixel(const glm::dvec3& p, int frame) const {
        const Pose& c = at(frame);
        return std::max(depth(p, frame), kMinDepth) * 2.0 *
               std::tan(c.fov_degrees * (3.14159265358979323846 / 360.0)) / double(image_height);
    }
};

/// Clustering parameters. Acceptable radii are [radius(1-tolerance), radius(1+tolerance)].
struct ClusterParams {
    double radius = 0.1;        ///< target radius R, scene units (pixels with `screen`)
    double tolerance = 0.3;     ///< t in [0, 1)
    double max_velocity = 1.0;  ///< vmax, scene units per second
    VelocityMode velocity = VelocityMode::Points;
    int min_points = 1;
    /// Frames a cluster keeps its id through a dip (below rmin or min_points, or without
    /// points), and frames after its end in which a cluster born where it was takes its id
    /// back (DESIGN "Coherence over time"); 0 = none, the plain algorithm.
    int grace = 0;
    /// The largest distance from a cluster's mean velocity to a member's velocity, units/s;
    /// absent = no bound (the plain, spatial-only algorithm, byte for byte).
    std::optional<double> max_velocity_spread;
    /// With a camera, `radius` and its bounds are in pixels of its image: a cluster centred at
    /// depth d has a world radius R·d·2·tan(fov/2)/image_height, its bounds checked at its own
    /// depth (cluster.radius_px in scenes). Absent: world units.
    std::optional<ScreenCamera> screen;

    /// Scene units per radius unit at `p`: 1 in world units, ScreenCamera::world_per_pixel with
    /// a camera.
    double world_per_unit(const glm::dvec3& p, int frame) const {
        return screen ? screen->world_per_pixel(p, frame) : 1.0;
    }

    double min_radius() const { return radius * (1.0 - tolerance); }
    double max_radius() const { return radius * (1.0 + tolerance); }
};

/// One frame of one cluster's life.
struct ClusterSample {
    int frame = 0;
    glm::vec3 center{0.0f};            ///< mean of the members
    float radius = 0.0f;               ///< largest member distance from the centre
    glm::vec3 velocity{0.0f};          ///< the velocity of the chosen mode, units/s
    glm::vec3 point_velocity{0.0f};    ///< mean member velocity, units/s
    glm::vec3 cluster_velocity{0.0f};  ///< finite difference of centres, units/s
    glm::vec3 normal{0.0f};            ///< normalised mean member normal (zero without normals)
    int count = 0;                     ///< member points
    float depth = 0.0f;          ///< with a ScreenCamera: the centre's depth along its view axis
    float screen_radius = 0.0f;  ///< with a ScreenCamera: the radius in pixels at that depth
    float trajectory_curvature = 0.0f; ///< curvature of the centre path, 1/units
    std::vector<float> features;       ///< member means, parallel to Tracks::feature_names
    /// A grace sample: the cluster kept its id through a dip. It may hold fewer than min_points
    /// points, a radius below rmin, or no points at all (then its centre is advected or
    /// interpolated and its radius, normal and features are carried); every point it holds lies
    /// within rmax of its centre and its centre moved at most max_velocity/fps.
    bool grace = false;
};

/// A cluster from birth to death, one sample per frame. Ids are never reused.
struct ClusterTrack {
    int id = 0;
    int birth = 0;  ///< first frame alive
    int death = 0;  ///< last frame alive
    std::optional<int> split_from;  ///< id of the cluster this one split from
    std::optional<int> merge_into;  ///< id of the cluster this one merged into
    std::vector<ClusterSample> samples;  ///< frames birth..death in order

    /// The sample of `frame`, clamped to the life.
    const ClusterSample& at(int frame) const {
        const int i = frame < birth ? 0 : frame > death ? death - birth : frame - birth;
        return samples[size_t(i)];
    }
    bool is_alive(int frame) const { return frame >= birth && frame <= death; }
};

/// Every cluster of one clustering run.
struct Tracks {
    double fps = 24.0;
    int first_frame = 0;
    int last_frame = -1;
    ClusterParams params;
    std::vector<std::string> feature_names;
    std::vector<ClusterTrack> clusters;  ///< ordered by id
};

}  // namespace mstamp::core
