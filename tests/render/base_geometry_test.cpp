// Base geometry of a frame: meshes get smooth normals, particles become spheres or a surface.
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/base_geometry.h"

namespace mstamp::render {
namespace {

// A tetrahedron-less "tent": two triangles folded along the x axis, counter-clockwise upwards.
core::Frame tent() {
    core::Frame f;
    f.positions = {{-1, 0, 0}, {1, 0, 0}, {0, 1, 1}, {0, 1, -1}};
    f.triangles = {{0, 1, 3}, {1, 0, 2}};
    return f;
}

TEST(BaseGeometry, MeshFrameGetsSmoothNormals) {
    SceneDesc s;
    BaseDesc base;
    base.material = 2;
    add_base_geometry(tent(), base, "cloth.0001.ply", s);
    ASSERT_EQ(s.meshes.size(), 1u);
    const MeshDesc& m = s.meshes[0];
    EXPECT_EQ(m.material, 2);
    ASSERT_EQ(m.normals.size(), 4u);
    // The two faces' normals are (0, 1, ±1)/√2 (equal areas): the shared edge's vertices get +y.
    EXPECT_NEAR(m.normals[0].y, 1.0f, 1e-5f);
    EXPECT_NEAR(m.normals[1].y, 1.0f, 1e-5f);
    EXPECT_NEAR(m.normals[2].z, -m.normals[2].y, 1e-5f);  // own face's normal only
}

TEST(BaseGeometry, ParticlesAsSpheresOrSurface) {
    core::Frame f;
    for (int i = 0; i < 5; ++i) f.positions.push_back({0.01f * float(i), 0, 0});
    SceneDesc s;
    BaseDesc base;
    base.mode = BaseMode::Spheres;
    base.sphere_radius = 0.05f;
    add_base_geometry(f, base, "water.0001.ply", s);
    ASSERT_EQ(s.spheres.size(), 1u);
    EXPECT_EQ(s.spheres[0].radii, std::vector<float>(5, 0.05f));
    base.mode = BaseMode::Surface;
    base.surfacing.particle_radius = 0.05f;
    base.surfacing.voxel_size = 0.02f;
    const SurfacingStats st = add_base_geometry(f, base, "water.0001.ply", s);
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(st.triangles, s.meshes[0].triangles.size());
    EXPECT_GT(st.triangles, 0u);
    base.mode = BaseMode::Hidden;
    add_base_geometry(f, base, "water.0001.ply", s);
    EXPECT_EQ(s.meshes.size() + s.spheres.size(), 2u);
}

TEST(BaseGeometry, FrameNotFittingTheModeIsAnError) {
    core::Frame points;
    points.positions = {{0, 0, 0}};
    SceneDesc s;
    BaseDesc base;
    EXPECT_THROW(add_base_geometry(points, base, "water.0001.ply", s), Error);
    base.mode = BaseMode::Spheres;
    base.sphere_radius = 0;
    EXPECT_THROW(add_base_geometry(points, base, "water.0001.ply", s), Error);
    base.sphere_radius = 0.1f;
    points.positions[0].x = NAN;
    EXPECT_THROW(add_base_geometry(points, base, "water.0001.ply", s), Error);
}

}  // namespace
}  // namespace mstamp::render
