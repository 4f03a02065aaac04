// Config validation: every bad key is reported at its own location.
#include "tools/sim/sim_config.h"

#include <gtest/gtest.h>

#include <glm/common.hpp>
#include <string>

#include "core/error.h"
#include "tests/sim/sim_test_util.h"
#include "tests/test_util.h"
#include "tools/sim/collider_motion.h"
#include "tools/sim/fluid_solver.h"

namespace mstamp::sim {
namespace {

using test::kSims;

const char* const kFluid = R"({"type": "fluid", "frames": 10, "fps": 24, "seed": 1,
    "fluid": {"spacing": 0.05}, "domain": {"min": [0, 0, 0], "max": [1, 1, 1]}, "blocks": []})";

std::string with(const std::string& base, const std::string& from, const std::string& to) {
    std::string s = base;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
}

TEST(SimConfig, ShippedScenariosLoadAtDemoSize) {
    for (const char* name : {"cloth_wave", "cloth_drape"}) {
        const ClothConfig c = load_cloth_config(kSims + name + ".json");
        EXPECT_EQ(scenario_type(kSims + name + ".json"), "cloth");
        EXPECT_EQ(c.grid, glm::ivec2(100, 100)) << name;
        EXPECT_EQ(c.solver.frames, 120) << name;
        EXPECT_EQ(c.solver.name, name);
    }
    const FluidConfig bump = load_fluid_config(kSims + "water_bump.json");
    EXPECT_EQ(bump.solver.frames, 120);
    // About 30,000 particles: count the block's lattice from its description.
    size_t particles = 0;
    for (const FluidBlock& b : bump.blocks) {
        const glm::ivec3 n(glm::floor((b.max - b.min) / bump.spacing));
        particles += size_t(n.x) * size_t(n.y) * size_t(n.z);
    }
    EXPECT_GT(particles, 25000u);
    EXPECT_LT(particles, 35000u);
    const FluidConfig collide = load_fluid_config(kSims + "water_collide.json");
    EXPECT_EQ(collide.emitters.size(), 2u);
    EXPECT_EQ(scenario_type(kSims + "water_collide.json"), "fluid");
}

TEST(SimConfig, BadValuesNameTheFileAndKey) {
    test::expect_error(
        [] {
            parse_fluid_config(with(kFluid, "\"spacing\": 0.05", "\"spacing\": -0.1"), "w.json");
        },
        {"w.json:/fluid/spacing", "must be > 0, got -0.1"});
    test::expect_error(
        [] { parse_fluid_config(with(kFluid, "\"frames\": 10", "\"frames\": 0"), "w.json"); },
        {"w.json:/frames", "must be in [1"});
    test::expect_error(
        [] {
            parse_fluid_config(with(kFluid, "\"type\": \"fluid\"", "\"type\": \"smoke\""),
                               "w.json");
        },
        {"w.json:/type", "unknown scenario type 'smoke'"});
    test::expect_error(
        [] {
            parse_fluid_config(with(kFluid, "\"seed\": 1", "\"seed\": 1, \"colour\": 3"), "w.json");
        },
        {"w.json:/colour", "unknown key"});
    test::expect_error(
        [] {
            parse_fluid_config(with(kFluid, "\"spacing\": 0.05", "\"spacing\": 0.05, \"visc\": 1"),
                               "w.json");
        },
        {"w.json:/fluid/visc", "unknown key"});
    test::expect_error(
        [] {
            parse_fluid_config(with(kFluid, "\"blocks\": []", "\"blocks\": [{\"min\": [0,0,0]}]"),
                               "w.json");
        },
        {"w.json:/blocks/0/max", "missing"});
    test::expect_error(
        [] {
            parse_fluid_config(
                with(kFluid, "\"blocks\": []", "\"colliders\": [{\"type\": \"torus\"}]"), "w.json");
        },
        {"w.json:/colliders/0/type", "unknown collider type 'torus'"});
    test::expect_error(
        [] {
            parse_fluid_config(
                with(kFluid, "\"blocks\": []",
                     "\"emitters\": [{\"type\": \"jet\", \"position\": [0,0,0], \"speed\": 1, "
                     "\"radius\": 0.1, \"start\": 2, \"end\": 1}]"),
                "w.json");
        },
        {"w.json:/emitters/0/end", "after start"});
    test::expect_error([] { parse_fluid_config("{\"type\": \"fluid\", ", "w.json"); },
                       {"w.json", "invalid JSON"});
    test::expect_error([] { parse_cloth_config(kFluid, "w.json"); },
                       {"w.json:/type", "this command simulates cloth"});
}

TEST(SimConfig, BadClothValuesNameTheKey) {
    const std::string cloth = R"({"type": "cloth", "frames": 5, "cloth": {"grid": [10, 10]},
        "handles": [{"uv": [0, 0]}]})";
    EXPECT_NO_THROW(parse_cloth_config(cloth, "c.json"));
    test::expect_error([&] { parse_cloth_config(with(cloth, "[10, 10]", "[1, 10]"), "c.json"); },
                       {"c.json:/cloth/grid", "[2, 4096]"});
    test::expect_error(
        [&] { parse_cloth_config(with(cloth, "\"uv\": [0, 0]", "\"uv\": [0, 2]"), "c.json"); },
        {"c.json:/handles/0/uv", "[0, 1]"});
    test::expect_error(
        [&] {
            parse_cloth_config(
                with(cloth, "\"grid\": [10, 10]", "\"grid\": [10, 10], \"bend_compliance\": -1"),
                "c.json");
        },
        {"c.json:/cloth/bend_compliance", "must be >= 0"});
    test::expect_error(
        [&] {
            parse_cloth_config(
                with(cloth, "\"frames\": 5", "\"frames\": 5, \"solver\": {\"substeps\": 0}"),
                "c.json");
        },
        {"c.json:/solver/substeps", "must be in [1"});
}

TEST(SimConfig, MovingCollidersAreCheckedKeyByKey) {
    const std::string box = R"({"type": "box", "center": [0.5, 0.5, 0.5], "size": [0.2, 0.2, 0.2]})";
    auto fluid = [&](const std::string& collider) {
        return with(kFluid, "\"blocks\": []", "\"colliders\": [" + collider + "]");
    };
    const std::string keyed =
        with(box, "}", R"(, "interpolation": "smooth", "keys": [{"t": 0}, {"t": 1, "center": [0.5, 0.2, 0.5], "axis": [1, 0, 0], "angle": 30}]})");
    const FluidConfig ok = parse_fluid_config(fluid(keyed), "w.json");
    ASSERT_EQ(ok.solver.colliders.size(), 1u);
    ASSERT_TRUE(ok.solver.colliders[0].motion);
    EXPECT_EQ(ok.solver.colliders[0].motion->keys.size(), 2u);
    // The first key's centre defaults to the collider's.
    EXPECT_EQ(ok.solver.colliders[0].motion->keys[0].center, glm::vec3(0.5f));
    // The default instability threshold covers the collider's speed (0.3 units/s × 1.5).
    EXPECT_GE(ok.solver.max_speed, 10.0f * 0.45f);

    const std::vector<std::pair<std::string, std::vector<std::string>>> bad = {
        {with(keyed, "\"t\": 1", "\"t\": 0"), {"w.json:/colliders/0/keys/1/t", "after the previous"}},
        {with(keyed, "\"angle\": 30", "\"angle\": 30, \"speed\": 2"),
         {"w.json:/colliders/0/keys/1/speed", "unknown key"}},
        {with(keyed, "\"smooth\"", "\"cubic\""), {"w.json:/colliders/0/interpolation", "linear or smooth"}},
        {with(keyed, "[{\"t\": 0}, ", "[{\"center\": [0, 0, 0]}, "), {"w.json:/colliders/0/keys/0/t", "missing"}},
        {with(box, "}", R"(, "keys": []})"), {"w.json:/colliders/0/keys", "at least one key"}},
        {R"({"type": "plane", "keys": [{"t": 0}]})", {"w.json:/colliders/0/keys", "only sphere, capsule and box"}},
        {with(box, "}", R"(, "keys": [{"t": 0}], "attach": {"gltf": "a.glb"}})"),
         {"w.json:/colliders/0/attach", "not both"}},
        {with(box, "}", R"(, "attach": {"gltf": "missing.glb", "clip": "c", "node": "n"}})"),
         {"w.json:/colliders/0/attach/gltf", "no such file"}},
        {R"({"type": "capsule", "a": [0, 0, 0], "b": [0, 0, 0], "radius": 0.1})", {"w.json:/colliders/0/b", "must differ"}},
        {R"({"type": "capsule", "a": [0, 0, 0], "b": [0, 1, 0]})", {"w.json:/colliders/0/radius", "missing"}},
    };
    for (const auto& [collider, expected] : bad) {
        try {
            parse_fluid_config(fluid(collider), "w.json");
            ADD_FAILURE() << "accepted " << collider;
        } catch (const Error& e) {
            for (const std::string& fragment : expected)
                EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
                    << e.what() << " lacks '" << fragment << "'";
        }
    }
}

TEST(SimConfig, AttachedCollidersNameTheirClipAndNode) {
    const std::string brushes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/butterfly.glb";
    auto fluid = [&](const std::string& attach) {
        return with(kFluid, "\"blocks\": []",
                    R"("colliders": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.1, "attach": )" +
                        attach + "}]");
    };
    const FluidConfig ok = parse_fluid_config(
        fluid(R"({"gltf": ")" + brushes + R"(", "clip": "takeoff", "node": "butterfly", "loop": false})"),
        "w.json");
    ASSERT_TRUE(ok.solver.colliders[0].motion);
    EXPECT_FALSE(ok.solver.colliders[0].motion->is_looping);
    // The takeoff clip moves the root node up: the sphere follows it.
    const Collider start = pose_at(ok.solver.colliders[0], 0.0), end = pose_at(ok.solver.colliders[0], 1.0);
    EXPECT_GT(end.center.y, start.center.y + 1.0f);
    test::expect_error(
        [&] {
            parse_fluid_config(fluid(R"({"gltf": ")" + brushes + R"(", "clip": "fly", "node": "butterfly"})"),
                               "w.json");
        },
        {"w.json:/colliders/0/attach/clip", "no clip 'fly'", "idle"});
    test::expect_error(
        [&] {
            parse_fluid_config(fluid(R"({"gltf": ")" + brushes + R"(", "clip": "idle", "node": "wing"})"),
                               "w.json");
        },
        {"w.json:/colliders/0/attach/node", "no node 'wing'", "wing_left"});
    test::expect_error(
        [&] {
            parse_fluid_config(
                fluid(R"({"gltf": ")" + brushes + R"(", "clip": "idle", "node": "butterfly", "speed": 1})"),
                "w.json");
        },
        {"w.json:/colliders/0/attach/speed", "unknown key"});
}

TEST(SimConfig, TubesAndFollowingHandlesAreChecked) {
    const std::string tube = R"({"type": "cloth", "frames": 5,
        "cloth": {"grid": [8, 5], "tube": {"center": [0, 1, 0], "radius": 0.2, "height": 0.5}},
        "handles": [{"uv": [0, 1]}]})";
    const ClothConfig ok = parse_cloth_config(tube, "t.json");
    ASSERT_TRUE(ok.tube);
    EXPECT_FLOAT_EQ(ok.tube->radius, 0.2f);
    test::expect_error([&] { parse_cloth_config(with(tube, "[8, 5]", "[7, 5]"), "t.json"); },
                       {"t.json:/cloth/grid", "even vertex count around"});
    test::expect_error(
        [&] { parse_cloth_config(with(tube, "\"grid\"", "\"corner\": [0, 0, 0], \"grid\""), "t.json"); },
        {"t.json:/cloth/corner", "a tube has no corner"});
    test::expect_error([&] { parse_cloth_config(with(tube, "\"height\": 0.5", "\"height\": 0.5, \"axis\": [1, 0, 0]"), "t.json"); },
                       {"t.json:/cloth/tube/axis", "unknown key"});
    const std::string dancer = std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/dancer.glb";
    test::expect_error(
        [&] {
            parse_cloth_config(with(tube, "{\"uv\": [0, 1]}",
                                    R"({"uv": [0, 1], "amplitude": 1, "follow": {"gltf": ")" + dancer +
                                        R"(", "clip": "dance", "node": "torso"}})"),
                               "t.json");
        },
        {"t.json:/handles/0/amplitude", "follows a node"});
    test::expect_error(
        [&] {
            parse_cloth_config(with(tube, "{\"uv\": [0, 1]}",
                                    R"({"uv": [0, 1], "follow": {"gltf": ")" + dancer +
                                        R"(", "clip": "dance", "node": "neck"}})"),
                               "t.json");
        },
        {"t.json:/handles/0/follow/node", "no node 'neck'", "torso"});
    // Scaled, a tube keeps an even count around.
    ClothConfig scaled = ok;
    apply_scale(scaled, 0.3);
    EXPECT_EQ(scaled.grid.x, 4);
    scaled = load_cloth_config(kSims + "body_shirt.json");
    apply_scale(scaled, 0.3);
    EXPECT_EQ(scaled.grid.x % 2, 0);
}

TEST(SimConfig, ScaleTradesResolution) {
    ClothConfig cloth = load_cloth_config(kSims + "cloth_wave.json");
    apply_scale(cloth, 0.1);
    EXPECT_EQ(cloth.grid, glm::ivec2(11, 11));
    apply_scale(cloth, 0.01);
    EXPECT_EQ(cloth.grid, glm::ivec2(3, 3));
    FluidConfig fluid = parse_fluid_config(kFluid, "w.json");
    apply_scale(fluid, 0.5);
    EXPECT_FLOAT_EQ(fluid.spacing, 0.1f);
}

}  // namespace
}  // namespace mstamp::sim
