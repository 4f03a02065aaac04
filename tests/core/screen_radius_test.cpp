// Camera-aware cluster radii: a sheet receding from the camera gets clusters of one size on
// screen with radius_px, world radii growing with depth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <vector>

#include "core/error.h"
#include "core/cluster/spatial_clustering.h"
#include "core/cluster/tracking.h"
#include "core/io/tracks_io.h"
#include "tests/core/cluster_scenes.h"

namespace mstamp {
namespace {

constexpr double kFps = 24.0;
constexpr int kFrames = 6;

/// A camera at (0, 0, back·frame) looking down -z (fov 40°, 270 pixels high): with `back`
/// > 0 it dollies away from the scene frame after frame.
core::ScreenCamera camera(double back) {
    core::ScreenCamera cam;
    cam.image_height = 270;
    cam.first_frame = 1;
    for (int f = 1; f <= kFrames; ++f) {
        core::ScreenCamera::Pose p;
        p.position = glm::dvec3(0.0, 0.0, back * f);
        p.forward = glm::dvec3(0.0, 0.0, -1.0);
        p.fov_degrees = 40.0;
        cam.poses.push_back(p);
    }
    return cam;
}

/// A flat sheet below the camera receding from depth 2 to 10 (y = -0.6, x in [-1.5, 1.5]),
/// 40,000 points drifting slowly along x (0.1 units/s).
core::Frame sheet_frame(int f) {
    core::Frame frame;
    frame.frame = f;
    for (uint64_t i = 0; i < 40000; ++i) {
        const double x = -1.5 + 3.0 * test::hash01(21, i) + 0.1 * f / kFps;
        const double z = -2.0 - 8.0 * test::hash01(22, i);
        frame.positions.push_back(glm::vec3(float(x), -0.6f, float(z)));
        frame.velocities.push_back(glm::vec3(0.1f, 0.0f, 0.0f));
    }
    return frame;
}

double mean_of(const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}
/// Coefficient of variation: standard deviation over mean.
double cv_of(const std::vector<double>& v) {
    const double m = mean_of(v);
    double s2 = 0.0;
    for (double x : v) s2 += (x - m) * (x - m);
    return std::sqrt(s2 / double(v.size())) / m;
}

/// Per cluster of every frame, from the labels: world radius, depth and radius in pixels.
struct Radii {
    std::vector<double> world, depth, pixels;
};

Radii run_sheet(const core::ClusterParams& params, const core::ScreenCamera& cam,
                core::Tracks* tracks = nullptr) {
    core::SpaceTimeClustering st(params, kFps);
    Radii r;
    for (int f = 1; f <= kFrames; ++f) {
        const core::Frame frame = sheet_frame(f);
        const std::vector<int32_t> labels = st.add_frame(frame, {}, core::FeatureTable{});
        std::map<int, std::vector<uint32_t>> members;
        for (size_t i = 0; i < labels.size(); ++i)
            if (labels[i] >= 0) members[labels[i]].push_back(uint32_t(i));
        for (const auto& [id, m] : members) {
            glm::dvec3 c(0.0);
            for (uint32_t p : m) c += glm::dvec3(frame.positions[p]);
            c /= double(m.size());
            double radius = 0.0;
            for (uint32_t p : m)
                radius = std::max(radius, glm::length(glm::dvec3(frame.positions[p]) - c));
            r.world.push_back(radius);
            r.depth.push_back(cam.depth(c, f));
            r.pixels.push_back(radius / cam.world_per_pixel(c, f));
        }
    }
    if (tracks) *tracks = st.finish();
    return r;
}

/// Mean of `value` over the clusters in the nearest and the farthest third of the depths.
std::pair<double, double> near_far(const Radii& r, const std::vector<double>& value) {
    std::vector<double> sorted = r.depth;
    std::sort(sorted.begin(), sorted.end());
    const double lo = sorted[sorted.size() / 3], hi = sorted[2 * sorted.size() / 3];
    std::vector<double> near, far;
    for (size_t i = 0; i < value.size(); ++i) {
        if (r.depth[i] <= lo) near.push_back(value[i]);
        if (r.depth[i] >= hi) far.push_back(value[i]);
    }
    return {mean_of(near), mean_of(far)};
}

TEST(ScreenRadius, ARecedingSheetGetsClustersOfOneSizeOnScreen) {
    for (double back : {0.0, 0.05}) {  // a still camera, then one dollying away
        const core::ScreenCamera cam = camera(back);
        core::ClusterParams px;
        px.radius = 8.0;  // pixels
        px.tolerance = 0.3;
        px.max_velocity = 2.0;
        px.screen = cam;
        core::Tracks tracks;
        const Radii with = run_sheet(px, cam, &tracks);
        ASSERT_GT(with.pixels.size(), 200u);
        // The same sheet with a world radius of about the same mean size.
        core::ClusterParams world = px;
        world.screen.reset();
        world.radius = mean_of(with.world) / 0.9;
        const Radii without = run_sheet(world, cam);
        const auto [near_world, far_world] = near_far(with, with.world);
        std::printf("camera back %.2f: radius_px 8: %zu cluster samples, pixel-radius CV %.3f, "
                    "world-radius CV %.3f (near %.3f, far %.3f); world radius %.3f: pixel-radius "
                    "CV %.3f, world-radius CV %.3f\n",
                    back, with.pixels.size(), cv_of(with.pixels), cv_of(with.world), near_world,
                    far_world, world.radius, cv_of(without.pixels), cv_of(without.world));
        EXPECT_LE(cv_of(with.pixels), 0.18);
        EXPECT_GT(cv_of(without.pixels), cv_of(with.pixels));
        // World radii follow the depth: the far third's are at least twice the near third's.
        EXPECT_GT(far_world, 2.0 * near_world);
        // Every cluster's radius in pixels lies within the bounds at its own depth.
        for (double p : with.pixels) {
            EXPECT_LE(p, px.max_radius() * (1.0 + 1e-5));
            EXPECT_GE(p, px.min_radius() * (1.0 - 1e-5));
        }
        // Samples record the depth and the radius in pixels.
        for (const core::ClusterTrack& t : tracks.clusters)
            for (const core::ClusterSample& s : t.samples) {
                EXPECT_NEAR(double(s.depth), cam.depth(glm::dvec3(s.center), s.frame), 1e-4);
                EXPECT_NEAR(double(s.screen_radius),
                            double(s.radius) / cam.world_per_pixel(glm::dvec3(s.center), s.frame),
                            1e-3);
            }
    }
}

TEST(ScreenRadius, SpatialClustersKeepTheirPixelBoundsAtTheirDepth) {
    const core::ScreenCamera cam = camera(0.0);
    core::ClusterParams px;
    px.radius = 8.0;
    px.tolerance = 0.3;
    px.screen = cam;
    const core::Frame frame = sheet_frame(1);
    std::vector<uint32_t> all(frame.size());
    std::iota(all.begin(), all.end(), 0u);
    for (size_t tile : {core::kSpatialTilePoints, size_t(5000)}) {
        const core::PointClusters c =
            core::cluster_spatially(frame.positions, frame.velocities, all, px, tile, 1);
        ASSERT_GT(c.size(), 50u);
        for (size_t k = 0; k < c.size(); ++k) {
            glm::dvec3 centre(0.0);
            for (const uint32_t* p = c.begin(k); p != c.end(k); ++p)
                centre += glm::dvec3(frame.positions[*p]);
            centre /= double(c.count(k));
            double r = 0.0;
            for (const uint32_t* p = c.begin(k); p != c.end(k); ++p)
                r = std::max(r, glm::length(glm::dvec3(frame.positions[*p]) - centre));
            const double pixels = r / cam.world_per_pixel(centre, 1);
            EXPECT_LE(pixels, px.max_radius() * (1.0 + 1e-9)) << "tile " << tile;
            EXPECT_GE(pixels, px.min_radius() * (1.0 - 1e-9)) << "tile " << tile;
        }
    }
}

TEST(ScreenRadius, TheCameraIsValidatedAndKeptInTracks) {
    core::ClusterParams p;
    p.radius = 8.0;
    p.screen = camera(0.05);
    core::Tracks tracks;
    tracks.params = p;
    core::ClusterTrack t;
    t.birth = t.death = 0;
    core::ClusterSample s;
    s.count = 3;
    s.depth = 4.5f;
    s.screen_radius = 7.25f;
    t.samples.push_back(s);
    tracks.first_frame = 0;
    tracks.last_frame = 0;
    tracks.clusters.push_back(t);
    const core::Tracks back = core::parse_tracks(core::encode_tracks(tracks), "t.json");
    ASSERT_TRUE(back.params.screen.has_value());
    EXPECT_EQ(back.params.screen->image_height, 270);
    ASSERT_EQ(back.params.screen->poses.size(), size_t(kFrames));
    EXPECT_EQ(back.params.screen->poses[2].position.z, p.screen->poses[2].position.z);
    EXPECT_EQ(back.clusters[0].samples[0].depth, 4.5f);
    EXPECT_EQ(back.clusters[0].samples[0].screen_radius, 7.25f);
    // A world radius writes neither the camera nor the sample fields.
    tracks.params.screen.reset();
    const std::string plain = core::encode_tracks(tracks);
    EXPECT_EQ(plain.find("camera"), std::string::npos);
    EXPECT_EQ(plain.find("screen_radius"), std::string::npos);

    core::ClusterParams bad = p;
    bad.screen->poses[1].forward = glm::dvec3(0.0, 0.0, -2.0);
    EXPECT_THROW(core::validate_cluster_params(bad, "scene.json:/layers/0/cluster"), Error);
    bad = p;
    bad.screen->image_height = 0;
    EXPECT_THROW(core::validate_cluster_params(bad, "scene.json:/layers/0/cluster"), Error);
}

}  // namespace
}  // namespace mstamp
