// Fluid surfacing: settings checked here, the level set and its mesh made by the OpenVDB
// module (render/surfacing_module.cpp, loaded on the first surfacing), then faces oriented
// outward and smooth normals.
#include "render/surfacing.h"

#include <chrono>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/mesh_geometry.h"
#include "core/module_loader.h"
#include "render/surfacing_backend.h"

namespace mstamp::render {

namespace {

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

// Six times the signed volume enclosed by the triangles (positive for outward faces).
double signed_volume6(const std::vector<glm::vec3>& p, const std::vector<glm::uvec3>& tris) {
    double v = 0;
    for (const glm::uvec3& t : tris) {
        const glm::dvec3 a(p[t.x]), b(p[t.y]), c(p[t.z]);
        v += glm::dot(a, glm::cross(b, c));
    }
    return v;
}

const SurfacingBackend& backend() {
    static const SurfacingBackend* const loaded = [] {
        using Entry = const SurfacingBackend* (*)();
        return reinterpret_cast<Entry>(core::module_entry(reinterpret_cast<const void*>(&signed_volume6),
                                                          "libmstamp_surfacing.so", "mstamp_surfacing_backend",
                                                          "surfacing"))();
    }();
    return *loaded;
}

}  // namespace

MeshDesc surface_particles(const std::vector<glm::vec3>& positions, const SurfacingSettings& settings,
                           int material, const std::string& where, SurfacingStats* stats) {
    const auto start = std::chrono::steady_clock::now();
    validate(positions, settings, where);
    MeshDesc mesh;
    mesh.name = "surface";
    mesh.material = material;
    size_t active = 0;
    if (!positions.empty()) {
        backend().mesh(positions, settings, mesh.positions, mesh.triangles, active);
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
