// The procedural shirt: the body's meridian in three parts, the armholes cut from its grid,
// the sleeves lofted from each armhole to its cuff.
#include "tools/sim/garment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <utility>

#include "core/error.h"
#include "tools/sim/random.h"

namespace mstamp::sim {
namespace {

constexpr float kPi = float(M_PI);

/// A point of the body's meridian: half width, half depth and height.
struct Section {
    float a, b, y;
};

Section lerp(const Section& p, const Section& q, float t) {
    return {p.a + (q.a - p.a) * t, p.b + (q.b - p.b) * t, p.y + (q.y - p.y) * t};
}

/// Two triangles on the quad (p, q, r, s), p→q along a row and p→r to the next one, with the
/// diagonal chosen by `parity` so that neighbouring quads alternate.
void add_quad(std::vector<glm::uvec3>& out, uint32_t p, uint32_t q, uint32_t r, uint32_t s,
              bool parity) {
    if (parity) {
        out.push_back({p, q, s});
        out.push_back({p, s, r});
    } else {
        out.push_back({p, q, r});
        out.push_back({q, s, r});
    }
}

/// Whether a triangle of [first, last) runs along the edge from → to.
bool has_directed_edge(const glm::uvec3* first, const glm::uvec3* last, uint32_t from,
                       uint32_t to) {
    for (const glm::uvec3* t = first; t != last; ++t)
        for (int e = 0; e < 3; ++e)
            if ((*t)[e] == from && (*t)[(e + 1) % 3] == to) return true;
    return false;
}

}  // namespace

GarmentMesh build_shirt(const ClothShirt& shirt, int around, int rows, float jitter, uint64_t seed,
                        const std::string& where) {
    MSTAMP_CHECK(around >= 8 && around % 2 == 0 && rows >= 6);
    // The meridian: hem → armpit → shoulder line → neck, rows shared by length.
    const Section hem{shirt.radius.x, shirt.radius.y, shirt.center.y};
    const Section armpit{shirt.radius.x, shirt.radius.y,
                         shirt.center.y + shirt.height - shirt.armhole};
    const Section shoulder{shirt.shoulder, shirt.radius.y, shirt.center.y + shirt.height};
    const Section neck{shirt.neck, shirt.neck, shoulder.y + shirt.yoke};
    const std::array<float, 3> length = {armpit.y - hem.y,
                                         std::hypot(shoulder.a - armpit.a, shoulder.y - armpit.y),
                                         std::hypot(shoulder.a - neck.a, neck.y - shoulder.y)};
    const float total = length[0] + length[1] + length[2];
    const int cells = rows - 1;
    const int cells_armhole = std::max(1, int(std::lround(float(cells) * length[1] / total)));
    const int cells_yoke = std::max(1, int(std::lround(float(cells) * length[2] / total)));
    const int cells_body = cells - cells_armhole - cells_yoke;
    if (cells_body < 1)
        throw Error(where, "a shirt needs more rows to reach from the hem to the neck (" +
                               std::to_string(rows) + " is too few)");
    const int row_armpit = cells_body, row_shoulder = cells_body + cells_armhole;
    std::vector<Section> sections(static_cast<size_t>(rows));
    for (int j = 0; j < rows; ++j) {
        if (j <= row_armpit)
            sections[size_t(j)] = lerp(hem, armpit, float(j) / float(cells_body));
        else if (j <= row_shoulder)
            sections[size_t(j)] =
                lerp(armpit, shoulder, float(j - row_armpit) / float(cells_armhole));
        else
            sections[size_t(j)] = lerp(shoulder, neck, float(j - row_shoulder) / float(cells_yoke));
    }
    const float spacing = total / float(cells);

    // Armholes: the cells of rows [row_armpit, row_shoulder) within the sleeve's width of each
    // side (θ = π/2 on the right, +x; 3π/2 on the left).
    const float half_angle = std::asin(std::min(1.0f, shirt.sleeve_radius / shirt.radius.y));
    const int hole_columns =
        std::max(1, int(std::lround(2.0f * half_angle / (2.0f * kPi / float(around)))));
    if (hole_columns + 2 > around / 2)
        throw Error(where, "the sleeves are too wide for the body at " + std::to_string(around) +
                               " vertices around");
    struct Hole {
        int first_column;  // cells [first_column, first_column + hole_columns)
        float side;        // +1 right, −1 left
    };
    const std::array<Hole, 2> holes = {
        Hole{int(std::lround(float(around) / 4.0f)) - hole_columns / 2, 1.0f},
        Hole{int(std::lround(3.0f * float(around) / 4.0f)) - hole_columns / 2, -1.0f}};

    GarmentMesh mesh;
    mesh.around = around;
    mesh.rows = rows;
    std::vector<glm::vec3> outward;
    mesh.body_vertex.assign(size_t(around) * size_t(rows), -1);
    // A cell cut out by an armhole; a vertex goes with the cells when all four around it go.
    auto in_hole_cell = [&](int i, int j) {
        if (j < row_armpit || j >= row_shoulder) return false;
        for (const Hole& h : holes)
            if (i >= h.first_column && i < h.first_column + hole_columns) return true;
        return false;
    };
    auto inside_hole = [&](int i, int j) {
        return in_hole_cell(i - 1, j - 1) && in_hole_cell(i, j);
    };
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < around; ++i) {
            if (inside_hole(i, j)) continue;
            const float theta = 2.0f * kPi * float(i) / float(around);
            const Section& s = sections[size_t(j)];
            mesh.body_vertex[size_t(i + around * j)] = int32_t(mesh.positions.size());
            mesh.positions.push_back({shirt.center.x + s.a * std::sin(theta), s.y,
                                      shirt.center.z + s.b * std::cos(theta)});
            outward.push_back(
                glm::normalize(glm::vec3(s.b * std::sin(theta), 0.0f, s.a * std::cos(theta))));
        }
    auto body = [&](int i, int j) {
        const int32_t k = mesh.body_vertex[size_t((i % around) + around * j)];
        MSTAMP_CHECK(k >= 0);
        return uint32_t(k);
    };
    // The body's quads, wound outwards like the tube's (θ then up), diagonals alternating.
    for (int j = 0; j + 1 < rows; ++j)
        for (int i = 0; i < around; ++i) {
            if (in_hole_cell(i, j)) continue;
            add_quad(mesh.triangles, body(i, j), body(i + 1, j), body(i, j + 1), body(i + 1, j + 1),
                     (i + j) % 2 == 0);
        }
    const size_t body_triangles = mesh.triangles.size();

    // Sleeves: ring 0 is the armhole's edge, walked round its cells; the last ring the cuff, a
    // circle about the sleeve's axis; rings between are lofted from one to the other, each loop
    // vertex keeping its angle about the axis (so the sleeve does not twist).
    mesh.sleeve_rings = std::max(2, int(std::lround(shirt.sleeve_length / spacing)));
    const float angle = shirt.sleeve_angle * kPi / 180.0f;
    for (const Hole& h : holes) {
        std::vector<uint32_t> loop;
        const int i0 = h.first_column, i1 = h.first_column + hole_columns;
        for (int i = i0; i < i1; ++i) loop.push_back(body(i, row_armpit));
        for (int j = row_armpit; j < row_shoulder; ++j) loop.push_back(body(i1, j));
        for (int i = i1; i > i0; --i) loop.push_back(body(i, row_shoulder));
        for (int j = row_shoulder; j > row_armpit; --j) loop.push_back(body(i0, j));
        const size_t n = loop.size();
        glm::vec3 origin(0.0f);
        for (uint32_t k : loop) origin += mesh.positions[k];
        origin /= float(n);
        const glm::vec3 axis(h.side * std::sin(angle), -std::cos(angle), 0.0f);
        const glm::vec3 e1(0.0f, 0.0f, 1.0f);
        const glm::vec3 e2 = glm::normalize(glm::cross(axis, e1));
        const glm::vec3 cuff_centre = origin + axis * shirt.sleeve_length;
        // The cuff's vertices are evenly spaced, turning the way the armhole's do about the
        // axis, and rotated to the armhole's angles on average so the sleeve does not twist.
        std::vector<float> phi(n);
        for (size_t m = 0; m < n; ++m) {
            glm::vec3 q = mesh.positions[loop[m]] - origin;
            q -= axis * glm::dot(q, axis);
            phi[m] = std::atan2(glm::dot(q, e2), glm::dot(q, e1));
        }
        float turning = 0.0f;
        for (size_t m = 0; m < n; ++m)
            turning += std::remainder(phi[(m + 1) % n] - phi[m], 2.0f * kPi);
        const float step = std::copysign(2.0f * kPi / float(n), turning);
        float sin_sum = 0.0f, cos_sum = 0.0f;
        for (size_t m = 0; m < n; ++m) {
            sin_sum += std::sin(phi[m] - step * float(m));
            cos_sum += std::cos(phi[m] - step * float(m));
        }
        const float start = std::atan2(sin_sum, cos_sum);
        std::vector<glm::vec3> cuff(n);
        for (size_t m = 0; m < n; ++m) {
            const float angle_m = start + step * float(m);
            cuff[m] = cuff_centre +
                      shirt.sleeve_radius * (std::cos(angle_m) * e1 + std::sin(angle_m) * e2);
        }
        std::vector<uint32_t> previous = loop;
        const size_t first_triangle = mesh.triangles.size();
        for (int r = 1; r <= mesh.sleeve_rings; ++r) {
            const float t = float(r) / float(mesh.sleeve_rings);
            std::vector<uint32_t> ring(n);
            for (size_t m = 0; m < n; ++m) {
                ring[m] = uint32_t(mesh.positions.size());
                const glm::vec3 p = (1.0f - t) * mesh.positions[loop[m]] + t * cuff[m];
                const glm::vec3 centre = (1.0f - t) * origin + t * cuff_centre;
                mesh.positions.push_back(p);
                glm::vec3 out = p - centre;
                out -= axis * glm::dot(out, axis);
                outward.push_back(glm::normalize(out));
            }
            for (size_t m = 0; m < n; ++m)
                add_quad(mesh.triangles, previous[m], previous[(m + 1) % n], ring[m],
                         ring[(m + 1) % n], (m + size_t(r)) % 2 == 0);
            previous = std::move(ring);
        }
        // The sleeve's first quads share the armhole's edges with the body; wound consistently,
        // each shared edge runs one way in the body and the other way in the sleeve.
        const glm::uvec3* all = mesh.triangles.data();
        const bool body_runs_forward =
            has_directed_edge(all, all + body_triangles, loop[0], loop[1]);
        if (body_runs_forward ==
            has_directed_edge(all + first_triangle, all + mesh.triangles.size(), loop[0], loop[1]))
            for (size_t t = first_triangle; t < mesh.triangles.size(); ++t)
                std::swap(mesh.triangles[t].y, mesh.triangles[t].z);
    }

    if (jitter > 0.0f)
        for (size_t k = 0; k < mesh.positions.size(); ++k)
            mesh.positions[k] += outward[k] * (jitter * spacing * signed_unit(seed, k, 0));
    return mesh;
}

}  // namespace mstamp::sim
