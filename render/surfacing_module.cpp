// The OpenVDB side of fluid surfacing, built as the module libmstamp_surfacing.so (see
// render/surfacing_backend.h): particles → narrow-band level set (ParticlesToLevelSet's
// spheres, or rasterizeSmoothSpheres' averaged spheres) → optional Gaussian smoothing →
// volumeToMesh with adaptivity.
#include <mutex>

#include <openvdb/openvdb.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointRasterizeSDF.h>
#include <openvdb/tools/Filter.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include "render/surfacing_backend.h"

namespace mstamp::render {

namespace {

// The particle list interface ParticlesToLevelSet reads (positions only: the radius is fixed).
class ParticleList {
public:
    using PosType = openvdb::Vec3R;
    explicit ParticleList(const std::vector<glm::vec3>& positions) : m_positions(positions) {}
    size_t size() const { return m_positions.size(); }
    void getPos(size_t n, openvdb::Vec3R& xyz) const {
        const glm::vec3& p = m_positions[n];
        xyz = openvdb::Vec3R(double(p.x), double(p.y), double(p.z));
    }

private:
    const std::vector<glm::vec3>& m_positions;
};

void initialize_openvdb_once() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

// Zhu & Bridson's averaged spheres over the particles, in a level set of the settings' voxels.
// The particles go into a point grid of cells about the search radius (its lookups stay
// within a cell's neighbours).
openvdb::FloatGrid::Ptr smooth_spheres(const std::vector<glm::vec3>& positions, const SurfacingSettings& s) {
    const double search = double(s.effective_search_radius());  // (2 × r is exact in float)
    std::vector<openvdb::Vec3R> points(positions.size());
    for (size_t i = 0; i < positions.size(); ++i)
        points[i] = openvdb::Vec3R(double(positions[i].x), double(positions[i].y), double(positions[i].z));
    const openvdb::math::Transform::Ptr cells = openvdb::math::Transform::createLinearTransform(search);
    const openvdb::points::PointDataGrid::Ptr grid =
        openvdb::points::createPointDataGrid<openvdb::points::NullCodec, openvdb::points::PointDataGrid>(points,
                                                                                                       *cells);
    const openvdb::math::Transform::Ptr voxels = openvdb::math::Transform::createLinearTransform(double(s.voxel_size));
    openvdb::FloatGrid::Ptr sdf = openvdb::points::rasterizeSmoothSpheres<openvdb::points::PointDataGrid,
                                                                           openvdb::FloatGrid>(
        *grid, double(s.particle_radius), search, double(s.half_width_voxels), voxels);
    sdf->setGridClass(openvdb::GRID_LEVEL_SET);
    return sdf;
}

void mesh_level_set(const std::vector<glm::vec3>& positions, const SurfacingSettings& settings,
                    std::vector<glm::vec3>& vertices, std::vector<glm::uvec3>& triangles, size_t& active_voxels) {
    initialize_openvdb_once();
    openvdb::FloatGrid::Ptr grid;
    if (settings.method == SurfacingSettings::Method::Smooth) {
        grid = smooth_spheres(positions, settings);
    } else {
        grid = openvdb::createLevelSet<openvdb::FloatGrid>(double(settings.voxel_size),
                                                           double(settings.half_width_voxels));
        openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
        raster.setRmin(1.5);
        raster.rasterizeSpheres(ParticleList(positions), double(settings.particle_radius));
        raster.finalize(true);
    }
    if (settings.smoothing_iterations > 0) {
        // A plain Gaussian over the narrow band, without LevelSetFilter's re-normalisation
        // after every pass (which costs seconds per frame): near the zero crossing the
        // filtered field is still close to a distance, which is all meshing needs.
        openvdb::tools::Filter<openvdb::FloatGrid> filter(*grid);
        filter.gaussian(1, settings.smoothing_iterations);
    }
    active_voxels = size_t(grid->activeVoxelCount());

    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> tris;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(*grid, points, tris, quads, 0.0, double(settings.adaptivity));
    vertices.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) vertices[i] = glm::vec3(points[i].x(), points[i].y(), points[i].z());
    triangles.clear();
    triangles.reserve(tris.size() + 2 * quads.size());
    for (const openvdb::Vec3I& t : tris) triangles.emplace_back(t.x(), t.y(), t.z());
    for (const openvdb::Vec4I& q : quads) {
        triangles.emplace_back(q[0], q[1], q[2]);
        triangles.emplace_back(q[0], q[2], q[3]);
    }
}

const SurfacingBackend kBackend{&mesh_level_set};

}  // namespace
}  // namespace mstamp::render

extern "C" const mstamp::render::SurfacingBackend* mstamp_surfacing_backend() { return &mstamp::render::kBackend; }
