// Kinematic colliders: keyed motion, the cloth and fluid kept out of moving solids, friction
// relative to the moving surface, momentum a paddle gives the water, determinism.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <string>

#include "core/io/ply_io.h"
#include "tests/sim/sim_test_util.h"
#include "tests/test_util.h"
#include "tools/sim/cloth_solver.h"
#include "tools/sim/collider_motion.h"
#include "tools/sim/fluid_solver.h"

namespace mstamp::sim {
namespace {

using test::worst_edge_strain;

TEST(ColliderMotion, KeysInterpolateLinearlyOrSmoothlyAndHoldOutside) {
    ColliderMotion m;
    m.keys = {{1.0, {0, 0, 0}, glm::quat(1, 0, 0, 0)},
              {3.0, {2, 0, 0}, glm::angleAxis(float(M_PI / 2), glm::vec3(0, 1, 0))}};
    EXPECT_EQ(m.frame_at(0.0).translation, glm::vec3(0, 0, 0));
    EXPECT_EQ(m.frame_at(5.0).translation, glm::vec3(2, 0, 0));
    EXPECT_NEAR(m.frame_at(1.5).translation.x, 0.5f, 1e-6f);
    // Halfway: half the turn.
    const glm::vec3 turned = m.frame_at(2.0).rotation * glm::vec3(1, 0, 0);
    EXPECT_NEAR(turned.x, std::cos(M_PI / 4), 1e-5);
    EXPECT_NEAR(turned.z, -std::sin(M_PI / 4), 1e-5);
    EXPECT_NEAR(m.max_speed(0.0f), 1.0f, 1e-5f);
    m.interpolation = KeyInterpolation::Smooth;
    EXPECT_NEAR(m.frame_at(1.5).translation.x, 2.0f * 0.15625f, 1e-6f);  // smoothstep(0.25)
    EXPECT_NEAR(m.frame_at(2.0).translation.x, 1.0f, 1e-6f);
    EXPECT_NEAR(m.max_speed(0.0f), 1.5f, 1e-5f);
}

TEST(ColliderMotion, SurfaceDisplacementFollowsTranslationAndRotation) {
    Collider c;
    c.type = ColliderType::Box;
    c.half_size = {0.5f, 0.1f, 0.5f};
    auto motion = std::make_shared<ColliderMotion>();
    motion->keys = {{0.0, {0, 1, 0}, glm::quat(1, 0, 0, 0)},
                    {1.0, {1, 1, 0}, glm::angleAxis(float(M_PI / 2), glm::vec3(0, 0, 1))}};
    c.motion = motion;
    const std::vector<PosedCollider> posed = pose_colliders({c}, 0.0, 1.0);
    ASSERT_TRUE(posed[0].is_moving);
    // The box stands turned 90° about z at (1, 1, 0): its long side is now vertical.
    glm::vec3 n;
    EXPECT_NEAR(posed[0].shape.distance({1.0f, 1.45f, 0.0f}, n), -0.05f, 1e-5f);
    EXPECT_NEAR(posed[0].shape.distance({1.45f, 1.0f, 0.0f}, n), 0.35f, 1e-5f);
    EXPECT_NEAR(n.x, 1.0f, 1e-5f);
    // The material point now at (1, 1.4, 0) was at (0.4, 1, 0) before the step (x turned to y).
    const glm::vec3 d = posed[0].surface_displacement({1.0f, 1.4f, 0.0f});
    EXPECT_NEAR(d.x, 0.6f, 1e-5f);
    EXPECT_NEAR(d.y, 0.4f, 1e-5f);
    EXPECT_NEAR(d.z, 0.0f, 1e-5f);
}

/// A curtain hanging from two pinned corners at y = 1.4, swept through by a capsule.
ClothConfig curtain_and_capsule() {
    return parse_cloth_config(R"({
        "type": "cloth", "frames": 48, "fps": 24, "seed": 5,
        "solver": {"substeps": 20, "iterations": 2, "damping": 0.2},
        "cloth": {"grid": [25, 25], "corner": [-0.6, 1.4, 0], "u": [1.2, 0, 0], "v": [0, -1.2, 0],
                  "density": 0.2, "shear_compliance": 0.1, "bend_compliance": 0.1,
                  "thickness": 0.02},
        "handles": [{"uv": [0, 0]}, {"uv": [1, 0]}],
        "colliders": [{"type": "capsule", "a": [-0.3, 0.7, 0], "b": [0.3, 0.7, 0], "radius": 0.12,
                       "friction": 0.3,
                       "keys": [{"t": 0, "center": [0, 0.7, -0.5]}, {"t": 0.3, "center": [0, 0.7, -0.5]},
                                {"t": 1.2, "center": [0, 0.7, 0.45]},
                                {"t": 2.0, "center": [0, 0.6, 0.45], "axis": [0, 1, 0], "angle": 60}]}]})",
                              "curtain.json");
}

TEST(MovingCollider, ClothNeverPenetratesASweepingCapsuleBeyondItsThickness) {
    const ClothConfig config = curtain_and_capsule();
    ClothSolver solver(config);
    const float thickness = config.thickness;
    float closest = 1e9f, furthest_push = 0.0f;
    for (int f = 1; f <= config.solver.frames; ++f) {
        solver.advance_frame();
        const Collider capsule = pose_at(config.solver.colliders[0], solver.time_seconds());
        for (const glm::vec3& p : solver.positions()) {
            glm::vec3 n;
            closest = std::min(closest, capsule.distance(p, n));
            furthest_push = std::max(furthest_push, p.z);
        }
    }
    std::printf(
        "closest distance to the capsule %.5f (thickness %.3f); curtain pushed to z = %.3f\n",
        double(closest), double(thickness), double(furthest_push));
    // The surface of the capsule is never crossed: at worst the thickness layer is entered.
    EXPECT_GE(closest, 0.0f);
    // The sweep really met the curtain: it carried the cloth well forward.
    EXPECT_GT(furthest_push, 0.4f);
}

TEST(MovingCollider, FrictionCarriesClothLyingOnAMovingPlatform) {
    // A small cloth lies on a box that starts sliding along +x at 0.5 units/s after 0.25 s.
    const std::string base = R"({
        "type": "cloth", "frames": 36, "fps": 24, "seed": 2,
        "solver": {"substeps": 20, "iterations": 2},
        "cloth": {"grid": [9, 9], "corner": [-0.15, 0.52, -0.15], "u": [0.3, 0, 0], "v": [0, 0, 0.3],
                  "thickness": 0.01},
        "colliders": [{"type": "box", "center": [0, 0.25, 0], "size": [1.5, 0.5, 1.5], "friction": FRICTION,
                       "keys": [{"t": 0.25, "center": [0, 0.25, 0]}, {"t": 2, "center": [0.875, 0.25, 0]}]}]})";
    auto mean_x = [&](const std::string& friction) {
        std::string text = base;
        text.replace(text.find("FRICTION"), 8, friction);
        ClothSolver solver(parse_cloth_config(text, "platform.json"));
        for (int f = 0; f < 36; ++f) solver.advance_frame();
        double x = 0.0;
        for (const glm::vec3& p : solver.positions()) x += double(p.x);
        return x / double(solver.positions().size());
    };
    // At 1.5 s the platform has moved 0.625; a frictionless one slides out from under the cloth.
    const double carried = mean_x("1.0"), slipping = mean_x("0.0");
    std::printf(
        "cloth moved %.4f on a rough platform, %.4f on a frictionless one (platform 0.625)\n",
        carried, slipping);
    EXPECT_NEAR(carried, 0.625, 0.06);
    EXPECT_NEAR(slipping, 0.0, 0.01);
}

/// A pond 0.24 deep in a long tank; a paddle crosses it along x at `speed` from t = 0.1 s to
/// 0.6 s. Gravity acts, so the water that is pushed piles up and runs on.
FluidConfig pond_with_paddle(float speed, float start_x) {
    char text[2048];
    std::snprintf(text, sizeof text, R"({
        "type": "fluid", "frames": 24, "fps": 24, "seed": 4,
        "solver": {"substeps": 8, "iterations": 3},
        "fluid": {"spacing": 0.03, "viscosity": 0.01},
        "domain": {"min": [-1.5, 0, 0], "max": [1.5, 0.8, 0.3]},
        "blocks": [{"min": [-1.5, 0, 0], "max": [1.5, 0.24, 0.3]}],
        "colliders": [{"type": "box", "center": [0, 0, 0], "size": [0.06, 0.5, 0.4],
                       "keys": [{"t": 0.1, "center": [%g, 0.2, 0.15]},
                                {"t": 0.6, "center": [%g, 0.2, 0.15]},
                                {"t": 0.7, "center": [%g, 0.7, 0.15]}]}]})",
                  double(start_x), double(start_x + 0.5f * speed), double(start_x + 0.5f * speed));
    return parse_fluid_config(text, "pond.json");
}

TEST(MovingCollider, FluidParticlesStayOutsideAMovingBox) {
    const FluidConfig config = pond_with_paddle(0.8f, -0.2f);
    FluidSolver solver(config);
    float closest = 1e9f;
    for (int f = 1; f <= config.solver.frames; ++f) {
        solver.advance_frame();
        const Collider box = pose_at(config.solver.colliders[0], solver.time_seconds());
        for (const glm::vec3& p : solver.positions()) {
            glm::vec3 n;
            closest = std::min(closest, box.distance(p, n));
        }
    }
    std::printf("closest particle to the moving box: %.5f (particle radius %.3f)\n",
                double(closest), 0.5 * double(config.spacing));
    EXPECT_GE(closest, 0.0f);
}

TEST(MovingCollider, PaddleMomentumHasTheSignAndSizeOfItsSweptWater) {
    // A paddle spanning the tank pushed at V through water of depth h is a piston in shallow
    // water: the water it sweeps, h · width · V · T, goes into waves running both ways at
    // c = √(g h), behind whose fronts the water moves at V (ahead it piles up, behind it follows
    // the paddle). Linear theory: momentum = 2 · (h · width · c · T) · V per unit density, i.e.
    // 2c/V times the swept water's momentum.
    const double h = 0.24, width = 0.3, c = std::sqrt(9.81 * h);
    struct Stroke {
        double momentum;  ///< Σ v_x of the particles (unit mass each)
        double swept;     ///< swept particles × paddle speed
        double theory;    ///< linear shallow-water momentum
    };
    auto push = [&](float speed) {
        const FluidConfig config = pond_with_paddle(speed, speed > 0 ? -0.3f : 0.3f);
        FluidSolver solver(config);
        // Frame 14 ≈ 0.58 s: late in the stroke, before the paddle lifts out.
        for (int f = 0; f < 14; ++f) solver.advance_frame();
        Stroke s{0.0, 0.0, 0.0};
        for (const glm::vec3& v : solver.velocities()) s.momentum += double(v.x);
        const double per_volume = 1.0 / std::pow(double(config.spacing), 3.0);
        const double t = solver.time_seconds() - 0.1, v = double(speed);
        s.swept = h * width * std::abs(v) * t * per_volume * v;
        s.theory = 2.0 * h * width * c * t * per_volume * v;
        return s;
    };
    for (float speed : {0.8f, -0.8f, 0.4f}) {
        const Stroke s = push(speed);
        std::printf(
            "paddle at %+.1f units/s: momentum %.1f, swept water × speed %.1f (ratio %.2f), "
            "shallow-water theory %.1f (ratio %.2f)\n",
            double(speed), s.momentum, s.swept, s.momentum / s.swept, s.theory,
            s.momentum / s.theory);
        // The water moves the way the paddle does, a few times the swept water's momentum, as
        // the theory says within its linear approximation (V/c is up to 0.5 here).
        EXPECT_GT(s.momentum / s.swept, 1.0) << speed;
        EXPECT_GT(s.momentum / s.theory, 0.6) << speed;
        EXPECT_LT(s.momentum / s.theory, 1.2) << speed;
    }
}

using test::kSims;

TEST(MovingCollider, ShirtWornByTheDancerStaysOutOfItsBodyAndFollowsItsChest) {
    ClothConfig config = load_cloth_config(kSims + "body_shirt.json");
    apply_scale(config, 0.3);
    ASSERT_TRUE(config.shirt);
    ClothSolver solver(config);
    const core::Frame rest = solver.output_frame();
    const std::vector<uint32_t> held = solver.handle_vertices();
    std::vector<glm::vec3> held_local;
    for (size_t h = 0; h < held.size(); ++h)
        held_local.push_back(
            config.handles[h].follow->frame_at(0.0).apply_inverse(rest.positions[held[h]]));
    float closest = 1e9f, worst_handle = 0.0f, sway = 0.0f;
    const RigidPose chest_rest = config.handles[0].follow->frame_at(0.0);
    // Through both arm raises (right 0.6-1.8 s, left 2.2-3.4 s).
    for (int f = 1; f <= 96; ++f) {
        solver.advance_frame();
        const double t = solver.time_seconds();
        for (const Collider& c : config.solver.colliders) {
            if (!c.motion) continue;
            const Collider posed = pose_at(c, t);
            for (const glm::vec3& p : solver.positions()) {
                glm::vec3 n;
                closest = std::min(closest, posed.distance(p, n));
            }
        }
        // How far the hem has swung from where the chest would have carried it rigidly.
        const RigidPose chest = config.handles[0].follow->frame_at(t);
        for (int i = 0; i < config.grid.x; ++i) {
            const uint32_t k = uint32_t(i);  // the hem is the body's row 0, its first vertices
            sway = std::max(sway, glm::length(chest.apply_inverse(solver.positions()[k]) -
                                              chest_rest.apply_inverse(rest.positions[k])));
        }
        for (size_t h = 0; h < held.size(); ++h) {
            const glm::vec3 expected = config.handles[h].follow->frame_at(t).apply(held_local[h]);
            worst_handle =
                std::max(worst_handle, glm::length(solver.positions()[held[h]] - expected));
        }
    }
    std::printf(
        "shirt: closest to the body %.5f (thickness %.3f), handles off their node by %.2g, hem "
        "swings up to %.3f from the chest's frame\n",
        double(closest), double(config.thickness), double(worst_handle), double(sway));
    EXPECT_GT(sway, 0.03f);  // it hangs and swings; it is not carried rigidly
    EXPECT_GE(closest, 0.0f);
    EXPECT_LT(worst_handle, 1e-5f);
    EXPECT_LT(worst_edge_strain(rest, solver.output_frame()), 0.05);
}

TEST(MovingCollider, SameBytesForOneAndTwoThreads) {
    auto cloth = [](size_t threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        ClothSolver solver(curtain_and_capsule());
        for (int f = 0; f < 30; ++f) solver.advance_frame();
        return core::encode_ply(solver.output_frame());
    };
    EXPECT_EQ(cloth(1), cloth(2));
    auto fluid = [](size_t threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        FluidSolver solver(pond_with_paddle(0.8f, -0.2f));
        for (int f = 0; f < 16; ++f) solver.advance_frame();
        return core::encode_ply(solver.output_frame());
    };
    EXPECT_EQ(fluid(1), fluid(2));
    ClothConfig shirt = load_cloth_config(kSims + "body_shirt.json");
    apply_scale(shirt, 0.3);
    auto worn = [&](size_t threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        ClothSolver solver(shirt);
        for (int f = 0; f < 20; ++f) solver.advance_frame();
        return core::encode_ply(solver.output_frame());
    };
    EXPECT_EQ(worn(1), worn(2));
}

}  // namespace
}  // namespace mstamp::sim
