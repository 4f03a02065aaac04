// Physical checks of the XPBD cloth: inextensibility, collisions, handles, determinism.
#include "tools/sim/cloth_solver.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <string>

#include "core/error.h"
#include "core/io/ply_io.h"
#include "tests/sim/sim_test_util.h"
#include "tests/test_util.h"
#include "tools/sim/simulation.h"

namespace mstamp::sim {
namespace {

using test::kSims;

using test::worst_edge_strain;

TEST(ClothSolver, DrapeKeepsEdgeLengthsAndNeverEntersTheSphere) {
    ClothConfig config = load_cloth_config(kSims + "cloth_drape.json");
    apply_scale(config, 0.3);
    const Collider* sphere = nullptr;
    for (const Collider& c : config.solver.colliders)
        if (c.type == ColliderType::Sphere) sphere = &c;
    ASSERT_NE(sphere, nullptr);
    ClothSolver solver(config);
    const core::Frame rest = solver.output_frame();
    double min_distance = 1e9;
    for (int f = 0; f < 72; ++f) {
        solver.advance_frame();
        for (const glm::vec3& p : solver.positions())
            min_distance = std::min(min_distance, double(glm::length(p - sphere->center)));
    }
    EXPECT_GE(min_distance, double(sphere->radius));
    const core::Frame last = solver.output_frame();
    EXPECT_LT(worst_edge_strain(rest, last), 0.05);
    // The sheet really fell: it ends well below where it started.
    EXPECT_LT(core::bounds_of(last.positions).max.y, core::bounds_of(rest.positions).min.y - 0.2f);
    // Normals are unit length and the topology is constant.
    EXPECT_EQ(last.triangles, rest.triangles);
    for (const glm::vec3& n : last.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
}

TEST(ClothSolver, WaveHandlesFollowTheirPathsAndTheSheetStaysInextensible) {
    ClothConfig config = load_cloth_config(kSims + "cloth_wave.json");
    apply_scale(config, 0.3);
    ASSERT_EQ(config.handles.size(), 2u);
    ClothSolver solver(config);
    const core::Frame rest = solver.output_frame();
    const std::vector<uint32_t> held = solver.handle_vertices();
    ASSERT_EQ(held.size(), 2u);
    // uv (0,0) and (1,0) are the first and last vertex of the first row.
    EXPECT_EQ(held[0], 0u);
    EXPECT_EQ(held[1], uint32_t(config.grid.x - 1));
    for (int f = 1; f <= 48; ++f) {
        solver.advance_frame();
        const double t = double(f) / config.solver.fps;
        for (size_t h = 0; h < held.size(); ++h) {
            const ClothHandle& handle = config.handles[h];
            const double offset =
                double(handle.amplitude) *
                (std::sin(2.0 * M_PI * double(handle.frequency) * t + double(handle.phase)) -
                 std::sin(double(handle.phase)));
            const glm::dvec3 expected =
                glm::dvec3(rest.positions[held[h]]) + glm::dvec3(handle.axis) * offset;
            const glm::dvec3 got(solver.positions()[held[h]]);
            ASSERT_LT(glm::length(got - expected), 1e-5) << "handle " << h << " frame " << f;
        }
    }
    EXPECT_LT(worst_edge_strain(rest, solver.output_frame()), 0.05);
}

TEST(ClothSolver, SameBytesForOneAndTwoThreads) {
    ClothConfig config = load_cloth_config(kSims + "cloth_drape.json");
    apply_scale(config, 0.3);
    auto run = [&](size_t threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        ClothSolver solver(config);
        for (int f = 0; f < 20; ++f) solver.advance_frame();
        return core::encode_ply(solver.output_frame());
    };
    const std::string one = run(1);
    EXPECT_EQ(one, run(2));
}

TEST(ClothSolver, UnstableRunStopsBeforeWritingTheFailingFrame) {
    ClothConfig config = load_cloth_config(kSims + "cloth_drape.json");
    apply_scale(config, 0.2);
    // Free fall reaches 9.81 × 3/24 ≈ 1.23 units/s at frame 3: over a 1.0 limit.
    config.solver.max_speed = 1.0f;
    test::ScratchDir dir;
    RunOptions options;
    options.out_dir = dir / "out";
    test::expect_error([&] { run_cloth(config, options); },
                       {"cloth_drape.json", "frame 3", "cloth solver went unstable"});
    EXPECT_TRUE(std::filesystem::exists(dir / "out/cloth.0002.ply"));
    EXPECT_FALSE(std::filesystem::exists(dir / "out/cloth.0003.ply"));
}

TEST(ClothSolver, TwoHandlesOnOneVertexIsAnError) {
    ClothConfig config = load_cloth_config(kSims + "cloth_wave.json");
    config.handles[1].uv = {0.001f, 0.0f};
    test::expect_error([&] { ClothSolver solver(config); },
                       {"cloth_wave.json:/handles/1/uv", "same vertex"});
}

}  // namespace
}  // namespace mstamp::sim
