// Fluid surfacing: settings checked here, the level set and its mesh made by the OpenVDB
// module (render/surfacing_module.cpp, loaded on the first surfacing), then faces oriented
// outward and smooth normals.
#include "render/surfacing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <tbb/parallel_for.h>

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
    if (s.min_neighbours < 0 || s.min_neighbours > 1000)
        throw Error(where, "min_neighbours must be in [0, 1000], got " + std::to_string(s.min_neighbours));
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

// The particles with at least `min_neighbours` others within `reach`, in their order: a grid
// of cells `reach` wide, each particle's count stopping once it is reached.
std::vector<glm::vec3> without_spray(const std::vector<glm::vec3>& positions, float reach, int min_neighbours) {
    const double inv = 1.0 / double(reach);
    auto cell_of = [&](const glm::vec3& p) {
        return glm::i64vec3(int64_t(std::floor(double(p.x) * inv)), int64_t(std::floor(double(p.y) * inv)),
                            int64_t(std::floor(double(p.z) * inv)));
    };
    auto key = [](const glm::i64vec3& c) {
        const uint64_t m = (uint64_t(1) << 21) - 1;
        return ((uint64_t(c.x) & m) << 42) | ((uint64_t(c.y) & m) << 21) | (uint64_t(c.z) & m);
    };
    std::vector<std::pair<uint64_t, uint32_t>> keyed(positions.size());
    for (size_t i = 0; i < positions.size(); ++i) keyed[i] = {key(cell_of(positions[i])), uint32_t(i)};
    std::sort(keyed.begin(), keyed.end());
    auto cell_range = [&](uint64_t k) {
        const auto lo = std::lower_bound(keyed.begin(), keyed.end(), std::make_pair(k, uint32_t(0)));
        auto hi = lo;
        while (hi != keyed.end() && hi->first == k) ++hi;
        return std::make_pair(lo, hi);
    };
    const float reach2 = reach * reach;
    std::vector<uint8_t> keep(positions.size(), 0);
    tbb::parallel_for(size_t(0), positions.size(), [&](size_t i) {
        const glm::vec3 p = positions[i];
        const glm::i64vec3 c = cell_of(p);
        // The home cell first: a particle inside the water finds its neighbours there.
        int found = 0;
        for (int k = 0; k < 27 && found < min_neighbours; ++k) {
            const int o = (k + 13) % 27;  // 13 is the offset (0, 0, 0)
            const auto [lo, hi] = cell_range(key(c + glm::i64vec3(o / 9 - 1, o / 3 % 3 - 1, o % 3 - 1)));
            for (auto it = lo; it != hi && found < min_neighbours; ++it) {
                if (it->second == i) continue;
                const glm::vec3 d = positions[it->second] - p;
                if (glm::dot(d, d) <= reach2) ++found;
            }
        }
        keep[i] = found >= min_neighbours;
    });
    std::vector<glm::vec3> kept;
    kept.reserve(positions.size());
    for (size_t i = 0; i < positions.size(); ++i)
        if (keep[i]) kept.push_back(positions[i]);
    return kept;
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
    std::vector<glm::vec3> filtered;
    if (settings.min_neighbours > 0)
        filtered = without_spray(positions, settings.effective_search_radius(), settings.min_neighbours);
    const std::vector<glm::vec3>& surfaced = settings.min_neighbours > 0 ? filtered : positions;
    if (!surfaced.empty()) {
        backend().mesh(surfaced, settings, mesh.positions, mesh.triangles, active);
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
        stats->spray = positions.size() - surfaced.size();
        stats->active_voxels = active;
        stats->triangles = mesh.triangles.size();
        stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return mesh;
}

}  // namespace mstamp::render
