// Physical checks of the position-based fluid: conservation, containment, density, energy.
#include "tools/sim/fluid_solver.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <string>

#include "core/error.h"
#include "core/io/ply_io.h"
#include "tests/sim/sim_test_util.h"
#include "tests/test_util.h"

namespace mstamp::sim {
namespace {

using test::kSims;

/// A column of water in the left part of a closed box (the classic dam break).
FluidConfig dam_break(int substeps) {
    return parse_fluid_config(R"({
        "type": "fluid", "frames": 60, "fps": 24, "seed": 3,
        "solver": {"substeps": )" +
                                  std::to_string(substeps) + R"(, "iterations": 3},
        "fluid": {"spacing": 0.02},
        "domain": {"min": [0, 0, 0], "max": [0.8, 0.6, 0.16]},
        "blocks": [{"min": [0, 0, 0], "max": [0.2, 0.4, 0.16]}]})",
                              "dam_break.json");
}

/// SPH density of every particle relative to rest, by brute force with the poly6 kernel of
/// radius 2 spacings, normalised by the same sum over a perfect cubic lattice.
std::vector<double> relative_densities(const std::vector<glm::vec3>& x, double spacing) {
    const double h = 2.0 * spacing, h2 = h * h;
    auto w = [&](double r2) { return r2 < h2 ? std::pow(h2 - r2, 3) : 0.0; };
    double rest = 0.0;
    for (int k = -2; k <= 2; ++k)
        for (int j = -2; j <= 2; ++j)
            for (int i = -2; i <= 2; ++i)
                rest += w(spacing * spacing * double(i * i + j * j + k * k));
    std::vector<double> rho(x.size(), 0.0);
    for (size_t a = 0; a < x.size(); ++a)
        for (size_t b = 0; b < x.size(); ++b) {
            const glm::dvec3 d = glm::dvec3(x[a]) - glm::dvec3(x[b]);
            rho[a] += w(glm::dot(d, d));
        }
    for (double& r : rho) r /= rest;
    return rho;
}

double potential_energy(const std::vector<glm::vec3>& x, double g) {
    double e = 0.0;
    for (const glm::vec3& p : x) e += g * double(p.y);
    return e;
}

double kinetic_energy(const std::vector<glm::vec3>& v) {
    double e = 0.0;
    for (const glm::vec3& u : v) e += 0.5 * double(glm::dot(u, u));
    return e;
}

struct DamBreakResult {
    size_t count = 0;
    double pe_start = 0.0, pe_end = 0.0;  // per unit mass and g, summed over particles
    double max_kinetic = 0.0, end_kinetic = 0.0;
    double max_density_start = 0.0, max_density_end = 0.0;
};

/// Runs the dam break, checking every frame that no particle is lost or leaves the box.
DamBreakResult run_dam_break(int substeps) {
    const FluidConfig config = dam_break(substeps);
    FluidSolver solver(config);
    DamBreakResult r;
    r.count = solver.size();
    r.pe_start = potential_energy(solver.positions(), 9.81);
    for (double d : relative_densities(solver.positions(), config.spacing))
        r.max_density_start = std::max(r.max_density_start, d);
    for (int f = 0; f < config.solver.frames; ++f) {
        solver.advance_frame();
        EXPECT_EQ(solver.size(), r.count) << "frame " << solver.frame();
        for (const glm::vec3& p : solver.positions())
            for (int a = 0; a < 3; ++a) {
                EXPECT_GE(p[a], config.domain_min[a]) << "frame " << solver.frame();
                EXPECT_LE(p[a], config.domain_max[a]) << "frame " << solver.frame();
            }
        r.max_kinetic = std::max(r.max_kinetic, kinetic_energy(solver.velocities()));
    }
    r.pe_end = potential_energy(solver.positions(), 9.81);
    r.end_kinetic = kinetic_energy(solver.velocities());
    for (double d : relative_densities(solver.positions(), config.spacing))
        r.max_density_end = std::max(r.max_density_end, d);
    std::printf(
        "dam break, %d substeps: pe %.1f -> %.1f, max kinetic %.1f, final kinetic %.2f, "
        "max density %.3f -> %.3f\n",
        substeps, r.pe_start, r.pe_end, r.max_kinetic, r.end_kinetic, r.max_density_start,
        r.max_density_end);
    return r;
}

TEST(FluidSolver, DamBreakAtTwoSubstepsCollapsesAndSettlesLower) {
    const DamBreakResult r = run_dam_break(2);
    ASSERT_EQ(r.count, 10u * 20u * 8u);
    // The column's centre of mass starts at 0.2 and ends well below it...
    EXPECT_NEAR(r.pe_start / (9.81 * double(r.count)), 0.2, 0.005);
    EXPECT_LT(r.pe_end / (9.81 * double(r.count)), 0.08);
    // ...no energy was created on the way, and what still moves at the end is a small part of
    // what the water once had.
    EXPECT_LT(r.max_kinetic, r.pe_start - r.pe_end);
    EXPECT_LT(r.end_kinetic, 0.1 * r.max_kinetic);
    // Even at this coarse step no clump forms (a collapsed solver reaches tens).
    EXPECT_LT(r.max_density_end, 2.0);
}

TEST(FluidSolver, DamBreakAtEightSubstepsKeepsRestDensity) {
    const DamBreakResult r = run_dam_break(8);
    // Seeded particles sit at the rest density by construction; settled water is compressed
    // by less than 10% anywhere.
    EXPECT_NEAR(r.max_density_start, 1.0, 0.03);
    EXPECT_LT(r.max_density_end, 1.10);
    EXPECT_LT(r.end_kinetic, 0.1 * r.max_kinetic);
}

TEST(FluidSolver, VorticityAndArtificialPressureCreateNoEnergy) {
    FluidConfig config = dam_break(4);
    config.vorticity = 0.5f;
    config.artificial_pressure = 0.1f;
    config.solver.frames = 12;
    FluidSolver solver(config);
    const double pe0 = potential_energy(solver.positions(), 9.81);
    for (int f = 0; f < config.solver.frames; ++f) {
        solver.advance_frame();
        const double released = pe0 - potential_energy(solver.positions(), 9.81);
        ASSERT_LT(kinetic_energy(solver.velocities()), std::max(released, 0.0) + 1e-3)
            << "frame " << f + 1;
    }
}

TEST(FluidSolver, JetsEmitUniqueIdsWithAges) {
    FluidConfig config = load_fluid_config(kSims + "water_collide.json");
    apply_scale(config, 0.3);
    FluidSolver solver(config);
    EXPECT_EQ(solver.size(), 0u);
    for (int f = 0; f < 6; ++f) solver.advance_frame();
    const core::Frame frame = solver.output_frame();
    ASSERT_GT(frame.size(), 0u);
    std::vector<int64_t> ids = frame.ids;
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
    EXPECT_EQ(ids.front(), 0);
    EXPECT_EQ(ids.back(), int64_t(ids.size()) - 1);
    const core::Attribute* age = frame.attribute("age");
    ASSERT_NE(age, nullptr);
    for (float a : age->values) {
        EXPECT_GE(a, 0.0f);
        EXPECT_LE(a, 6.0f);
    }
}

TEST(FluidSolver, BumpScenarioKeepsParticlesOutOfTheBumpAndInTheDomain) {
    FluidConfig config = load_fluid_config(kSims + "water_bump.json");
    apply_scale(config, 0.25);
    ASSERT_EQ(config.solver.colliders.size(), 1u);
    const Collider bump = config.solver.colliders[0];
    FluidSolver solver(config);
    const size_t count = solver.size();
    for (int f = 0; f < 24; ++f) {
        solver.advance_frame();
        ASSERT_EQ(solver.size(), count);
        for (const glm::vec3& p : solver.positions()) {
            // Distance to the bump's cylinder axis, computed here from its description.
            const glm::vec3 d = p - bump.center;
            const glm::vec3 radial = d - glm::dot(d, bump.normal) * bump.normal;
            ASSERT_GE(glm::length(radial), bump.radius - 1e-4f) << "frame " << solver.frame();
            for (int a = 0; a < 3; ++a) {
                ASSERT_GE(p[a], config.domain_min[a]);
                ASSERT_LE(p[a], config.domain_max[a]);
            }
        }
    }
}

TEST(FluidSolver, SameBytesForOneAndTwoThreads) {
    FluidConfig config = load_fluid_config(kSims + "water_collide.json");
    apply_scale(config, 0.3);
    auto run = [&](size_t threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        FluidSolver solver(config);
        for (int f = 0; f < 12; ++f) solver.advance_frame();
        return core::encode_ply(solver.output_frame());
    };
    const std::string one = run(1);
    EXPECT_EQ(one, run(2));
}

TEST(FluidSolver, RunawaySpeedStopsNamingTheFrame) {
    // A block falling freely in the middle of the box reaches 9.81 × 3/24 ≈ 1.23 units/s at
    // frame 3, over a limit of 1.
    FluidConfig config = parse_fluid_config(R"({
        "type": "fluid", "frames": 10, "solver": {"substeps": 2, "max_speed": 1.0},
        "fluid": {"spacing": 0.05}, "domain": {"min": [0, 0, 0], "max": [1, 2, 1]},
        "blocks": [{"min": [0.4, 1.4, 0.4], "max": [0.6, 1.6, 0.6]}]})",
                                            "fall.json");
    FluidSolver solver(config);
    solver.advance_frame();
    solver.advance_frame();
    test::expect_error([&] { solver.advance_frame(); },
                       {"fall.json", "frame 3", "fluid solver went unstable"});
}

TEST(FluidSolver, TooCoarseSpacingIsAnError) {
    FluidConfig config = dam_break(2);
    apply_scale(config, 0.01);
    test::expect_error([&] { FluidSolver solver(config); },
                       {"dam_break.json:/fluid/spacing", "too coarse"});
}

}  // namespace
}  // namespace mstamp::sim
