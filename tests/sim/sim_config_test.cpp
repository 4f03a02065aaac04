// Config validation: every bad key is reported at its own location.
#include "tools/sim/sim_config.h"

#include <gtest/gtest.h>

#include <glm/common.hpp>
#include <string>

#include "core/error.h"
#include "tests/test_util.h"
#include "tools/sim/fluid_solver.h"

namespace mstamp::sim {
namespace {

const std::string kSims = std::string(MSTAMP_SOURCE_DIR) + "/scenes/sims/";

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
