// Small analytic meshes for tests: subdivided icosahedron, open cylinder, flat grid.
#pragma once

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <map>
#include <utility>
#include <vector>

namespace mstamp::test {

struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;  ///< counter-clockwise seen from outside
};

/// An icosahedron subdivided `levels` times, vertices projected on the sphere of `radius`.
inline Mesh icosphere(float radius, int levels) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<glm::vec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (glm::vec3& v : p) v = glm::normalize(v);
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<unsigned, unsigned>, unsigned> mid;
        auto midpoint = [&](unsigned a, unsigned b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            p.push_back(glm::normalize(p[a] + p[b]));
            return mid[key] = unsigned(p.size() - 1);
        };
        std::vector<glm::uvec3> next;
        for (const glm::uvec3& tri : f) {
            const unsigned a = midpoint(tri.x, tri.y), b = midpoint(tri.y, tri.z),
                           c = midpoint(tri.z, tri.x);
            next.push_back({tri.x, a, c});
            next.push_back({tri.y, b, a});
            next.push_back({tri.z, c, b});
            next.push_back({a, b, c});
        }
        f = std::move(next);
    }
    for (glm::vec3& v : p) v *= radius;
    return {p, f};
}

/// A latitude-longitude sphere: `around` segments, `rows` bands, one vertex at each pole.
/// Skinny triangles near the poles, high-valence pole vertices.
inline Mesh uv_sphere(float radius, int around, int rows) {
    Mesh m;
    m.positions.push_back({0, 0, radius});
    for (int j = 1; j < rows; ++j)
        for (int i = 0; i < around; ++i) {
            const float theta = float(M_PI) * float(j) / float(rows);
            const float phi = 2.0f * float(M_PI) * float(i) / float(around);
            m.positions.push_back({radius * std::sin(theta) * std::cos(phi),
                                   radius * std::sin(theta) * std::sin(phi),
                                   radius * std::cos(theta)});
        }
    m.positions.push_back({0, 0, -radius});
    auto at = [&](int j, int i) { return unsigned(1 + (j - 1) * around + (i % around)); };
    const unsigned south = unsigned(m.positions.size() - 1);
    for (int i = 0; i < around; ++i) m.triangles.push_back({0, at(1, i), at(1, i + 1)});
    for (int j = 1; j + 1 < rows; ++j)
        for (int i = 0; i < around; ++i) {
            m.triangles.push_back({at(j, i), at(j + 1, i), at(j + 1, i + 1)});
            m.triangles.push_back({at(j, i), at(j + 1, i + 1), at(j, i + 1)});
        }
    for (int i = 0; i < around; ++i)
        m.triangles.push_back({south, at(rows - 1, i + 1), at(rows - 1, i)});
    return m;
}

/// An open cylinder around z from 0 to `height`, `around` segments by `rings` rows of quads.
inline Mesh cylinder(float radius, int around, int rings, float height) {
    Mesh m;
    for (int j = 0; j <= rings; ++j)
        for (int i = 0; i < around; ++i) {
            const float a = 2.0f * float(M_PI) * float(i) / float(around);
            m.positions.push_back(
                {radius * std::cos(a), radius * std::sin(a), height * float(j) / float(rings)});
        }
    for (int j = 0; j < rings; ++j)
        for (int i = 0; i < around; ++i) {
            const unsigned a = unsigned(j * around + i),
                           b = unsigned(j * around + (i + 1) % around);
            const unsigned c = a + unsigned(around), d = b + unsigned(around);
            m.triangles.push_back({a, b, d});
            m.triangles.push_back({a, d, c});
        }
    return m;
}

/// A flat grid in the z = 0 plane of `nx` by `ny` vertices spaced `step`, normals +z.
inline Mesh grid(int nx, int ny, float step) {
    Mesh m;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            m.positions.push_back({step * float(i), step * float(j), 0.0f});
    for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
            const unsigned a = unsigned(j * nx + i), b = a + 1, c = a + unsigned(nx), d = c + 1;
            m.triangles.push_back({a, b, d});
            m.triangles.push_back({a, d, c});
        }
    return m;
}

}  // namespace mstamp::test
