// Particles → narrow-band level set (ParticlesToLevelSet's spheres, or rasterizeSmoothSpheres'
// averaged spheres) → optional Gaussian smoothing → volumeToMesh with adaptivity → triangles
// with smooth normals.
#include "render/surfacing.h"

#include <chrono>
#include <cmath>
#include <mutex>
#include <string>

#include <openvdb/openvdb.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointRasterizeSDF.h>
#include <openvdb/tools/Filter.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include "core/error.h"
#include "core/mesh_geometry.h"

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

std::string vec_str(const glm::vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
    return buf;
}

void validate(const std::vector<glm::vec3>& positions, const SurfacingSettings& s, const std::string& where) {
    const auto positive = [](float x) { return std::isfinite(x) && x > 0; };
    if (!positive(s.particle_radius))
        throw Error(where, "particle radius must be finite and > 0, got " + std::to_string(s.particle_radius));
    if (!positive(s.voxel_size))
        throw Error(where, "voxel size must be finite and > 0, got " + std::to_string(s.voxel_size));
    if (s.particle_radius < 1.5f * s.voxel_size)
        throw Error(where, "particle radius " + std::to_string(s.particle_radius) + " spans under 1.5 voxels of " +
                               std::to_string(s.voxel_size) + " (use a voxel size of at most radius / 1.5)");
    if (s.smoothing_iterations < 0 || s.smoothing_iterations > 100)
        throw Error(where, "smoothing iterations must be in [0, 100], got " + std::to_string(s.smoothing_iterations));
    if (!(s.adaptivity >= 0 && s.adaptivity <= 1))
        throw Error(where, "adaptivity must be in [0, 1], got " + std::to_string(s.adaptivity));
    if (!(std::isfinite(s.search_radius) && s.search_radius >= 0))
        throw Error(where, "search radius must be finite and >= 0 (0: twice the particle radius), got " +
                               std::to_string(s.search_radius));
    if (s.search_radius > 0 && s.search_radius < s.particle_radius)
        throw Error(where, "search radius " + std::to_string(s.search_radius) + " is under the particle radius " +
                               std::to_string(s.particle_radius));
    if (!(s.half_width_voxels >= 2 && s.half_width_voxels <= 64))
        throw Error(where, "narrow-band half width must be in [2, 64] voxels");
    // Coordinates beyond about 2^30 voxels overflow OpenVDB's integer coordinates.
    const float limit = 1e9f * s.voxel_size;
    for (size_t i = 0; i < positions.size(); ++i) {
        const glm::vec3& p = positions[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error(where, "particle " + std::to_string(i) + " position " + vec_str(p) + " is not finite");
        if (std::abs(p.x) > limit || std::abs(p.y) > limit || std::abs(p.z) > limit)
            throw Error(where, "particle " + std::to_string(i) + " position " + vec_str(p) +
                                   " is too far out for voxels of " + std::to_string(s.voxel_size));
    }
}

// Zhu & Bridson's averaged spheres over the particles, in a level set of the settings' voxels.
// The particles go into a point grid of cells about the search radius (its lookups stay
// within a cell's neighbours).
openvdb::FloatGrid::Ptr smooth_spheres(const std::vector<glm::vec3>& positions, const SurfacingSettings& s) {
    const double search = s.search_radius > 0 ? double(s.search_radius) : 2.0 * double(s.particle_radius);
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

// Six times the signed volume enclosed by the triangles (positive for outward faces).
double signed_volume6(const std::vector<glm::vec3>& p, const std::vector<glm::uvec3>& tris) {
    double v = 0;
    for (const glm::uvec3& t : tris) {
        const glm::dvec3 a(p[t.x]), b(p[t.y]), c(p[t.z]);
        v += glm::dot(a, glm::cross(b, c));
    }
    return v;
}

}  // namespace

MeshDesc surface_particles(const std::vector<glm::vec3>& positions, const SurfacingSettings& settings,
                           int material, const std::string& where, SurfacingStats* stats) {
    const auto start = std::chrono::steady_clock::now();
    validate(positions, settings, where);
    initialize_openvdb_once();
    MeshDesc mesh;
    mesh.name = "surface";
    mesh.material = material;
    size_t active = 0;
    if (!positions.empty()) {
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
        active = size_t(grid->activeVoxelCount());

        std::vector<openvdb::Vec3s> points;
        std::vector<openvdb::Vec3I> triangles;
        std::vector<openvdb::Vec4I> quads;
        openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.0, double(settings.adaptivity));
        mesh.positions.resize(points.size());
        for (size_t i = 0; i < points.size(); ++i) mesh.positions[i] = glm::vec3(points[i].x(), points[i].y(), points[i].z());
        mesh.triangles.reserve(triangles.size() + 2 * quads.size());
        for (const openvdb::Vec3I& t : triangles) mesh.triangles.emplace_back(t.x(), t.y(), t.z());
        for (const openvdb::Vec4I& q : quads) {
            mesh.triangles.emplace_back(q[0], q[1], q[2]);
            mesh.triangles.emplace_back(q[0], q[2], q[3]);
        }
        // volumeToMesh orders the corners one way for every face: make them counter-clockwise
        // seen from outside (the level set is negative inside, so the enclosed volume is > 0).
        if (signed_volume6(mesh.positions, mesh.triangles) < 0)
            for (glm::uvec3& t : mesh.triangles) std::swap(t.y, t.z);
        mesh.normals = core::vertex_normals(mesh.positions, mesh.triangles);
        // A vertex only on degenerate faces has no normal; give it any unit one (it is not seen).
        for (glm::vec3& n : mesh.normals)
            if (!(glm::dot(n, n) > 0)) n = glm::vec3(0, 1, 0);
    }
    if (stats) {
        stats->particles = positions.size();
        stats->active_voxels = active;
        stats->triangles = mesh.triangles.size();
        stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return mesh;
}

}  // namespace mstamp::render
