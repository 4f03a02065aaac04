// The procedural shirt: one closed-up, consistently wound surface with four openings (hem,
// neck, two cuffs), facing away from the body, and what the config accepts.
#include "tools/sim/garment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <numeric>
#include <utility>

#include "core/error.h"
#include "core/mesh_geometry.h"
#include "tests/sim/sim_test_util.h"
#include "tests/test_util.h"
#include "tools/sim/cloth_solver.h"
#include "tools/sim/sim_config.h"

namespace mstamp::sim {
namespace {

ClothShirt shipped_shape() {
    return load_cloth_config(test::kSims + "body_shirt.json").shirt.value();
}

/// Directed edge → how many triangles run along it.
std::map<std::pair<uint32_t, uint32_t>, int> directed_edges(const GarmentMesh& m) {
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (const glm::uvec3& t : m.triangles)
        for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
    return edges;
}

int find(std::vector<int>& parent, int k) {
    while (parent[size_t(k)] != k) k = parent[size_t(k)] = parent[size_t(parent[size_t(k)])];
    return k;
}

TEST(Garment, ShirtIsOneConsistentlyWoundSurfaceWithFourOpenings) {
    for (const auto& [around, rows] : {std::pair{64, 44}, std::pair{20, 14}, std::pair{8, 6}}) {
        SCOPED_TRACE(std::to_string(around) + " x " + std::to_string(rows));
        const GarmentMesh m = build_shirt(shipped_shape(), around, rows, 0.0f, 1, "s.json");
        // Every vertex is used, and all of them hang together.
        std::vector<int> parent(m.positions.size());
        std::iota(parent.begin(), parent.end(), 0);
        std::vector<int> uses(m.positions.size(), 0);
        for (const glm::uvec3& t : m.triangles)
            for (int e = 0; e < 3; ++e) {
                ++uses[t[e]];
                parent[size_t(find(parent, int(t[e])))] = find(parent, int(t[(e + 1) % 3]));
            }
        for (size_t k = 0; k < uses.size(); ++k) {
            EXPECT_GT(uses[k], 0) << "vertex " << k;
            EXPECT_EQ(find(parent, int(k)), find(parent, 0)) << "vertex " << k;
        }
        // Wound consistently: no edge runs the same way twice; an edge with no twin is on an
        // opening, and the openings' edges form 4 loops of (around + around + 2 cuffs).
        const auto edges = directed_edges(m);
        std::map<uint32_t, uint32_t> next;
        for (const auto& [edge, count] : edges) {
            EXPECT_EQ(count, 1) << edge.first << "→" << edge.second;
            if (!edges.count({edge.second, edge.first})) {
                EXPECT_FALSE(next.count(edge.first))
                    << "an opening passes " << edge.first << " twice";
                next[edge.first] = edge.second;
            }
        }
        int loops = 0;
        std::map<uint32_t, bool> seen;
        std::vector<size_t> lengths;
        for (const auto& [start, unused] : next) {
            if (seen[start]) continue;
            ++loops;
            size_t length = 0;
            for (uint32_t k = start; !seen[k]; k = next.at(k)) {
                seen[k] = true;
                ++length;
            }
            lengths.push_back(length);
        }
        EXPECT_EQ(loops, 4);
        std::sort(lengths.begin(), lengths.end());
        ASSERT_EQ(lengths.size(), 4u);
        EXPECT_EQ(lengths[2], size_t(around));  // hem and neck
        EXPECT_EQ(lengths[3], size_t(around));
        EXPECT_EQ(lengths[0], lengths[1]);  // the cuffs
        // Facing out: on the body every vertex normal points away from the vertical axis, on a
        // sleeve away from its ring's centre.
        const std::vector<glm::vec3> normals = core::vertex_normals(m.positions, m.triangles);
        const ClothShirt s = shipped_shape();
        size_t body_vertices = 0;
        for (int32_t k : m.body_vertex) body_vertices += k >= 0;
        // (The armholes' edges are left out: where a sleeve's underside meets the body's side
        // their normals are the two faces' average, which may lean either way.)
        std::vector<bool> seam(m.positions.size(), false);
        for (const glm::uvec3& t : m.triangles)
            if (std::max({t.x, t.y, t.z}) >= body_vertices)
                for (int e = 0; e < 3; ++e) seam[t[e]] = true;
        for (size_t k = 0; k < body_vertices; ++k) {
            if (seam[k]) continue;
            const glm::vec3 p = m.positions[k] - s.center;
            EXPECT_GT(glm::dot(normals[k], glm::vec3(p.x, 0.0f, p.z)), 0.0f) << "vertex " << k;
        }
        const size_t ring = lengths[0];
        for (size_t first = body_vertices; first < m.positions.size(); first += ring) {
            glm::vec3 centre(0.0f);
            for (size_t k = first; k < first + ring; ++k) centre += m.positions[k];
            centre /= float(ring);
            for (size_t k = first; k < first + ring; ++k)
                EXPECT_GT(glm::dot(normals[k], m.positions[k] - centre), 0.0f) << "vertex " << k;
        }
    }
}

TEST(Garment, ShirtFitsTheShapeItWasGiven) {
    const ClothShirt s = shipped_shape();
    const GarmentMesh m = build_shirt(s, 64, 44, 0.0f, 1, "s.json");
    float top = -1e9f, bottom = 1e9f, widest = 0.0f, deepest = 0.0f;
    for (int i = 0; i < m.around; ++i) {
        const glm::vec3 hem = m.positions[size_t(m.body_vertex[size_t(i)])];
        const glm::vec3 neck =
            m.positions[size_t(m.body_vertex[size_t(i + m.around * (m.rows - 1))])];
        EXPECT_NEAR(hem.y, s.center.y, 1e-6f);
        EXPECT_NEAR(neck.y, s.center.y + s.height + s.yoke, 1e-5f);
        EXPECT_NEAR(glm::length(glm::vec2(neck.x, neck.z) - glm::vec2(s.center.x, s.center.z)),
                    s.neck, 1e-5f);
    }
    size_t body_vertices = 0;
    for (int32_t k : m.body_vertex) body_vertices += k >= 0;
    for (size_t k = 0; k < body_vertices; ++k) {
        top = std::max(top, m.positions[k].y);
        bottom = std::min(bottom, m.positions[k].y);
        widest = std::max(widest, std::abs(m.positions[k].x - s.center.x));
        deepest = std::max(deepest, std::abs(m.positions[k].z - s.center.z));
    }
    EXPECT_NEAR(widest, s.shoulder, 1e-5f);
    EXPECT_NEAR(deepest, s.radius.y, 1e-5f);
    // The cuffs: rings of the sleeve's radius, the sleeve's length out along its axis, which
    // leans out from the vertical by the sleeve's angle.
    const size_t per_sleeve = (m.positions.size() - body_vertices) / 2;
    const size_t ring = per_sleeve / size_t(m.sleeve_rings);
    for (int side = 0; side < 2; ++side) {
        glm::vec3 centre(0.0f);
        const size_t first = body_vertices + size_t(side) * per_sleeve + per_sleeve - ring;
        for (size_t k = first; k < first + ring; ++k) centre += m.positions[k];
        centre /= float(ring);
        for (size_t k = first; k < first + ring; ++k)
            EXPECT_NEAR(glm::length(m.positions[k] - centre), s.sleeve_radius, 1e-5f);
        EXPECT_LT(centre.y, s.center.y + s.height - s.armhole / 2);
        EXPECT_GT(std::abs(centre.x - s.center.x), s.shoulder);
    }
}

TEST(Garment, BadShirtsAreErrorsNamingTheKey) {
    const std::string shirt = R"({"type": "cloth", "frames": 5,
        "cloth": {"grid": [16, 12], "shirt": {"center": [0, 1, 0], "radius": [0.2, 0.18],
                  "height": 0.6, "shoulder": 0.26, "sleeve": {"length": 0.2, "radius": 0.07}}}})";
    const ClothConfig ok = parse_cloth_config(shirt, "s.json");
    ASSERT_TRUE(ok.shirt);
    EXPECT_FLOAT_EQ(ok.shirt->neck, 0.6f * 0.18f);
    EXPECT_FLOAT_EQ(ok.shirt->armhole, 0.3f * 0.6f);
    EXPECT_FLOAT_EQ(ok.shirt->sleeve_angle, 20.0f);
    auto with = [&](const std::string& from, const std::string& to) {
        std::string s = shirt;
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    const std::vector<std::pair<std::pair<std::string, std::string>, std::vector<std::string>>>
        bad = {
            {{"[16, 12]", "[15, 12]"}, {"s.json:/cloth/grid", "even vertex count around"}},
            {{"[16, 12]", "[16, 5]"}, {"s.json:/cloth/grid", "at least 6 rows"}},
            {{"[0.2, 0.18]", "[0.2]"}, {"s.json:/cloth/shirt/radius", "half width, half depth"}},
            {{"[0.2, 0.18]", "[0.2, -1]"}, {"s.json:/cloth/shirt/radius", "> 0"}},
            {{"\"shoulder\": 0.26", "\"shoulder\": 0.1"},
             {"s.json:/cloth/shirt/shoulder", "at least"}},
            {{"\"height\": 0.6", "\"height\": 0.6, \"armhole\": 0.7"},
             {"s.json:/cloth/shirt/armhole", "less than the height"}},
            {{"\"height\": 0.6", "\"height\": 0.6, \"neck\": 0.19"},
             {"s.json:/cloth/shirt/neck", "less than"}},
            {{"\"radius\": 0.07", "\"radius\": 0.3"},
             {"s.json:/cloth/shirt/sleeve/radius", "half depth"}},
            {{"\"radius\": 0.07", "\"radius\": 0.07, \"angle\": 100"},
             {"s.json:/cloth/shirt/sleeve/angle", "[0, 90]"}},
            {{"\"length\": 0.2, ", ""}, {"s.json:/cloth/shirt/sleeve/length", "missing"}},
            {{"\"grid\"", "\"tube\": {}, \"grid\""}, {"s.json:/cloth/tube", "a shirt has no"}},
            {{"\"height\": 0.6", "\"height\": 0.6, \"collar\": 1"},
             {"s.json:/cloth/shirt/collar", "unknown key"}},
        };
    for (const auto& [edit, fragments] : bad) {
        SCOPED_TRACE(edit.second);
        const std::string text = with(edit.first, edit.second);
        test::expect_error([&] { parse_cloth_config(text, "s.json"); },
                           {fragments.at(0), fragments.at(1)});
    }
    // Too coarse to cut: a shirt of 8 around with sleeves nearly as deep as the body.
    ClothShirt wide = *ok.shirt;
    wide.sleeve_radius = 0.179f;
    test::expect_error([&] { build_shirt(wide, 8, 12, 0.0f, 1, "s.json:/cloth/shirt"); },
                       {"s.json:/cloth/shirt", "too wide"});
    // A handle in an armhole has no vertex to hold.
    ClothConfig held = ok;
    held.solver.where = "s.json";
    ClothHandle h;
    h.uv = {0.25f, 0.72f};
    held.handles.push_back(h);
    test::expect_error([&] { ClothSolver solver(held); }, {"s.json:/handles/0/uv", "armhole"});
}

TEST(Garment, ShirtLinksKeepItsEdgesAndSettleWithoutStretching) {
    // Hung by nothing but its neck in still air, the shirt's edges keep their rest lengths.
    ClothConfig config = load_cloth_config(test::kSims + "body_shirt.json");
    apply_scale(config, 0.3);
    config.solver.colliders.clear();
    for (ClothHandle& h : config.handles) h.follow.reset();
    ClothSolver solver(config);
    const core::Frame rest = solver.output_frame();
    for (int f = 0; f < 24; ++f) solver.advance_frame();
    EXPECT_LT(test::worst_edge_strain(rest, solver.output_frame()), 0.05);
    for (uint32_t k : solver.handle_vertices()) EXPECT_EQ(solver.positions()[k], rest.positions[k]);
}

}  // namespace
}  // namespace mstamp::sim
