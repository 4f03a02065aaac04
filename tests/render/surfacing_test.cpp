// Fluid surfacing: a dense ball of particles becomes a closed mesh of the expected radius.
#include <cmath>
#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "core/error.h"
#include "render/surfacing.h"

namespace mstamp::render {
namespace {

// Points of a cubic lattice of spacing `h` inside the ball of radius `R` around `c`.
std::vector<glm::vec3> ball(const glm::vec3& c, float R, float h) {
    std::vector<glm::vec3> p;
    const int n = int(std::ceil(R / h));
    for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j)
            for (int k = -n; k <= n; ++k) {
                const glm::vec3 d(float(i) * h, float(j) * h, float(k) * h);
                if (glm::length(d) <= R) p.push_back(c + d);
            }
    return p;
}

// Every undirected edge is used by exactly two triangles, once in each direction.
bool is_closed_and_oriented(const MeshDesc& m) {
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (const glm::uvec3& t : m.triangles)
        for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
    for (const auto& [edge, count] : directed) {
        if (count != 1) return false;
        auto back = directed.find({edge.second, edge.first});
        if (back == directed.end() || back->second != 1) return false;
    }
    return true;
}

struct BallCheck {
    double mean_distance = 0;
    size_t outward = 0;
};

BallCheck check_ball(const MeshDesc& m, const glm::vec3& c) {
    BallCheck b;
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3 d = m.positions[i] - c;
        b.mean_distance += double(glm::length(d));
        if (glm::dot(d, m.normals[i]) > 0) ++b.outward;
    }
    b.mean_distance /= double(m.positions.size());
    return b;
}

TEST(Surfacing, DenseBallBecomesClosedSphereOfExpectedRadius) {
    const glm::vec3 c(0.3f, -0.2f, 1.0f);
    const float R = 0.4f, h = 0.025f;
    SurfacingSettings s;
    s.particle_radius = 0.05f;
    s.voxel_size = 0.02f;
    SurfacingStats stats;
    const MeshDesc m = surface_particles(ball(c, R, h), s, 3, "ball", &stats);
    ASSERT_GT(m.triangles.size(), 1000u);
    EXPECT_EQ(m.material, 3);
    EXPECT_EQ(stats.triangles, m.triangles.size());
    EXPECT_GT(stats.active_voxels, 0u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    EXPECT_TRUE(is_closed_and_oriented(m));
    // The union of the spheres reaches R + particle radius from the centre (the lattice's
    // outermost points lie within h/2 of the ball's boundary).
    const BallCheck b = check_ball(m, c);
    EXPECT_NEAR(b.mean_distance, double(R + s.particle_radius), 2.0 * double(s.voxel_size));
    EXPECT_EQ(b.outward, m.positions.size());
    // Counter-clockwise outward faces enclose a positive volume near that of the sphere.
    double v6 = 0;
    for (const glm::uvec3& t : m.triangles)
        v6 += double(glm::dot(m.positions[t.x] - c, glm::cross(m.positions[t.y] - c, m.positions[t.z] - c)));
    const double r = double(R + s.particle_radius);
    EXPECT_NEAR(v6 / 6.0, 4.0 / 3.0 * M_PI * r * r * r, 0.1 * 4.0 / 3.0 * M_PI * r * r * r);
}

TEST(Surfacing, SmoothingAndAdaptivityKeepTheBall) {
    const glm::vec3 c(0.0f);
    const std::vector<glm::vec3> p = ball(c, 0.3f, 0.03f);
    SurfacingSettings s;
    s.particle_radius = 0.05f;
    s.voxel_size = 0.02f;
    const MeshDesc uniform = surface_particles(p, s, 0, "ball");
    s.smoothing_iterations = 2;
    s.adaptivity = 0.5f;
    const MeshDesc smooth = surface_particles(p, s, 0, "ball");
    EXPECT_LT(smooth.triangles.size(), uniform.triangles.size());  // adaptivity merges flat regions
    const BallCheck b = check_ball(smooth, c);
    EXPECT_NEAR(b.mean_distance, 0.35, 2.0 * 0.02);
    EXPECT_EQ(b.outward, smooth.positions.size());
}

SurfacingSettings smooth_settings() {
    SurfacingSettings s;
    s.method = SurfacingSettings::Method::Smooth;
    s.particle_radius = 0.05f;
    s.voxel_size = 0.02f;
    return s;
}

TEST(SmoothSurfacing, DenseBallIsAClosedSphereInsideTheUnionOfSpheres) {
    const glm::vec3 c(0.3f, -0.2f, 1.0f);
    const float R = 0.4f;
    const MeshDesc m = surface_particles(ball(c, R, 0.025f), smooth_settings(), 0, "ball");
    ASSERT_GT(m.triangles.size(), 1000u);
    EXPECT_TRUE(is_closed_and_oriented(m));
    const BallCheck b = check_ball(m, c);
    EXPECT_EQ(b.outward, m.positions.size());
    // The averaged position sits inside the boundary particles: the surface lies between the
    // ball and the union of spheres around it.
    EXPECT_GT(b.mean_distance, double(R));
    EXPECT_LT(b.mean_distance, double(R + 0.05f));
}

TEST(SmoothSurfacing, ALoneParticleIsItsSphere) {
    const glm::vec3 c(0.1f, 0.2f, 0.3f);
    const MeshDesc m = surface_particles({c}, smooth_settings(), 0, "one");
    ASSERT_GT(m.triangles.size(), 20u);
    EXPECT_TRUE(is_closed_and_oriented(m));
    EXPECT_NEAR(check_ball(m, c).mean_distance, 0.05, 0.5 * 0.02);
}

// A sheet of particles 1.5 radii apart, two layers thick: the union of spheres has a bump over
// every particle; the averaged spheres are flat to a fraction of that.
TEST(SmoothSurfacing, ASparseSheetStaysASheetWithoutItsBumps) {
    const float h = 0.075f;
    std::vector<glm::vec3> sheet;
    for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 24; ++j)
            for (int k = 0; k < 2; ++k) sheet.push_back({float(i) * h, float(j) * h, float(k) * h});
    auto top_roughness = [&](const SurfacingSettings& s) {
        const MeshDesc m = surface_particles(sheet, s, 0, "sheet");
        EXPECT_TRUE(is_closed_and_oriented(m));
        // Heights of the top face away from the edges.
        double sum = 0, sum2 = 0;
        size_t n = 0;
        for (size_t v = 0; v < m.positions.size(); ++v) {
            const glm::vec3 p = m.positions[v];
            if (m.normals[v].z < 0.5f || p.z < 0.5f * h || p.x < 4 * h || p.x > 19 * h || p.y < 4 * h || p.y > 19 * h)
                continue;
            sum += double(p.z);
            sum2 += double(p.z) * double(p.z);
            ++n;
        }
        EXPECT_GT(n, 100u);
        const double mean = sum / double(n);
        return std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean));
    };
    SurfacingSettings spheres = smooth_settings();
    spheres.method = SurfacingSettings::Method::Spheres;
    const double bumpy = top_roughness(spheres), smooth = top_roughness(smooth_settings());
    EXPECT_GT(bumpy, 0.01);  // the bumps of the union: 2 cm RMS on 5 cm spheres (0.1 mm smooth)
    EXPECT_LT(smooth, 0.25 * bumpy) << "spheres " << bumpy << ", smooth " << smooth;
}

TEST(SmoothSurfacing, SearchRadiusUnderTheParticleRadiusIsAnError) {
    SurfacingSettings s = smooth_settings();
    s.search_radius = 0.04f;
    try {
        surface_particles({glm::vec3(0.0f)}, s, 0, "water.0003.ply");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("water.0003.ply: search radius"), std::string::npos) << e.what();
    }
}

// Spray: particles with fewer than min_neighbours others within the search radius are left
// out. A dense ball keeps its surface; three lone drops (one a pair, each with one neighbour)
// and a small clump of three are dropped at 3, the clump kept at 2, everything at 0.
TEST(SmoothSurfacing, SprayUnderMinNeighboursIsLeftOut) {
    const glm::vec3 c(0.0f, 0.0f, 0.0f);
    std::vector<glm::vec3> p = ball(c, 0.3f, 0.025f);
    const size_t ball_points = p.size();
    p.push_back({2.0f, 0.0f, 0.0f});                                  // alone
    p.push_back({0.0f, 2.0f, 0.0f});                                  // a pair, 0.06 apart
    p.push_back({0.0f, 2.06f, 0.0f});
    for (int k = 0; k < 3; ++k) p.push_back({0.0f, 0.0f, 2.0f + 0.04f * float(k)});  // a clump of 3
    auto far_vertices = [](const MeshDesc& m) {
        size_t n = 0;
        for (const glm::vec3& v : m.positions) n += glm::length(v) > 1.0f;
        return n;
    };
    SurfacingSettings s = smooth_settings();  // search radius 0.1
    SurfacingStats stats;
    const MeshDesc all = surface_particles(p, s, 0, "spray", &stats);
    EXPECT_EQ(stats.spray, 0u);
    EXPECT_GT(far_vertices(all), 0u);

    s.min_neighbours = 3;
    const MeshDesc three = surface_particles(p, s, 0, "spray", &stats);
    EXPECT_EQ(stats.particles, p.size());
    EXPECT_EQ(stats.spray, 6u);  // the lone drop, the pair and the clump (two neighbours each at most)
    EXPECT_EQ(far_vertices(three), 0u);
    EXPECT_TRUE(is_closed_and_oriented(three));
    const BallCheck b = check_ball(three, c);
    EXPECT_EQ(b.outward, three.positions.size());
    // The ball is the ball without the spray: the same mesh as surfacing it alone.
    const MeshDesc alone = surface_particles(std::vector<glm::vec3>(p.begin(), p.begin() + ptrdiff_t(ball_points)),
                                             s, 0, "ball");
    EXPECT_EQ(three.positions, alone.positions);
    EXPECT_EQ(three.triangles, alone.triangles);

    s.min_neighbours = 2;
    surface_particles(p, s, 0, "spray", &stats);
    EXPECT_EQ(stats.spray, 3u);  // the lone drop and the pair; the clump's points have two each

    s.min_neighbours = -1;
    try {
        surface_particles(p, s, 0, "water.0003.ply");
        ADD_FAILURE() << "a negative min_neighbours was taken";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "water.0003.ply: min_neighbours must be in [0, 1000], got -1");
    }
}

TEST(Surfacing, NoParticlesGiveAnEmptyMesh) {
    const MeshDesc m = surface_particles({}, SurfacingSettings{}, 0, "empty");
    EXPECT_TRUE(m.positions.empty());
    EXPECT_TRUE(m.triangles.empty());
}

TEST(Surfacing, BadInputIsAnError) {
    const std::vector<glm::vec3> ok = {glm::vec3(0.0f)};
    SurfacingSettings s;
    auto message = [&](const std::vector<glm::vec3>& p, const SurfacingSettings& settings) -> std::string {
        try {
            surface_particles(p, settings, 0, "water.0012.ply");
        } catch (const Error& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_EQ(message({glm::vec3(0.0f), glm::vec3(NAN, 0, 0)}, s),
              "water.0012.ply: particle 1 position (nan, 0, 0) is not finite");
    SurfacingSettings r0 = s;
    r0.particle_radius = 0;
    EXPECT_NE(message(ok, r0).find("particle radius must be finite and > 0"), std::string::npos);
    SurfacingSettings v0 = s;
    v0.voxel_size = -1;
    EXPECT_NE(message(ok, v0).find("voxel size must be finite and > 0"), std::string::npos);
    SurfacingSettings coarse = s;
    coarse.voxel_size = s.particle_radius;
    EXPECT_NE(message(ok, coarse).find("under 1.5 voxels"), std::string::npos);
    SurfacingSettings adapt = s;
    adapt.adaptivity = 2;
    EXPECT_NE(message(ok, adapt).find("adaptivity"), std::string::npos);
    EXPECT_NE(message({glm::vec3(1e30f, 0, 0)}, s).find("too far out"), std::string::npos);
}

}  // namespace
}  // namespace mstamp::render
