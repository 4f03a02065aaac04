// End-to-end tests of `mstamp simulate`: tiny runs of the shipped scenarios, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/io/ply_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

const std::string kSims = std::string(MSTAMP_SOURCE_DIR) + "/scenes/sims/";

struct Scenario {
    const char* kind;
    const char* config;
    const char* stem;
    const char* scale;
};

TEST(CliSimulate, TinyRunsOfAllScenariosAreReadBackByInfo) {
    const Scenario scenarios[] = {{"cloth", "cloth_wave", "cloth", "0.1"},
                                  {"cloth", "cloth_drape", "cloth", "0.1"},
                                  {"fluid", "water_bump", "water", "0.25"},
                                  {"fluid", "water_collide", "water", "0.3"}};
    for (const Scenario& s : scenarios) {
        test::ScratchDir dir;
        const std::string out = dir / "out";
        test::CliResult r =
            test::mstamp_cli(std::string("simulate ") + s.kind + " " + kSims + s.config +
                             ".json --out " + out + " --scale " + s.scale + " --frames 4");
        ASSERT_EQ(r.code, 0) << s.config << ": " << r.output;
        EXPECT_NE(r.output.find(std::string(s.config) + ": 4 frames"), std::string::npos)
            << r.output;
        EXPECT_NE(r.output.find(" s -> "), std::string::npos) << r.output;
        r = test::mstamp_cli("info '" + out + "/" + s.stem + ".####.ply'");
        ASSERT_EQ(r.code, 0) << s.config << ": " << r.output;
        EXPECT_NE(r.output.find("frames     1-4 (4)"), std::string::npos) << r.output;
        if (std::string(s.kind) == "cloth") {
            EXPECT_NE(r.output.find("channels   position, velocity, normal"), std::string::npos)
                << r.output;
            EXPECT_NE(r.output.find("triangles  200"), std::string::npos)
                << r.output;  // 11×11 grid
        } else {
            EXPECT_NE(r.output.find("channels   position, velocity, id"), std::string::npos)
                << r.output;
            EXPECT_NE(r.output.find("age"), std::string::npos) << r.output;
        }
    }
}

TEST(CliSimulate, MovingCollidersAreWrittenAsMeshesBesideTheFrames) {
    test::ScratchDir dir;
    test::CliResult r = test::mstamp_cli("simulate fluid " + kSims + "hand_pond.json --scale 0.2 --frames 3 --out " +
                                         (dir / "pond"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (int f = 1; f <= 3; ++f) {
        const core::Frame hand = core::read_ply(dir / ("pond/colliders.000" + std::to_string(f) + ".ply"));
        // The scoop: five boxes of 12 triangles, with normals.
        EXPECT_EQ(hand.triangles.size(), 60u);
        EXPECT_TRUE(hand.has_normals());
    }
    // A scenario whose colliders stand still writes none.
    r = test::mstamp_cli("simulate cloth " + kSims + "cloth_drape.json --scale 0.1 --frames 2 --out " + (dir / "drape"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "drape/colliders.0001.ply"));
}

TEST(CliSimulate, BadInputExitsTwoWithOneLine) {
    test::ScratchDir dir;
    const std::string wave = kSims + "cloth_wave.json";
    test::CliResult r = test::mstamp_cli("simulate smoke " + wave + " --out " + (dir / "o"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("unknown scenario kind 'smoke'"), std::string::npos) << r.output;

    r = test::mstamp_cli("simulate fluid " + wave + " --out " + (dir / "o"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("cloth_wave.json:/type: is 'cloth'"), std::string::npos) << r.output;

    test::write_text(dir / "neg.json",
                     R"({"type": "fluid", "frames": 5, "fluid": {"spacing": -0.02},
        "domain": {"min": [0, 0, 0], "max": [1, 1, 1]}})");
    r = test::mstamp_cli("simulate fluid " + (dir / "neg.json") + " --out " + (dir / "o"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("neg.json:/fluid/spacing: must be > 0, got -0.02"), std::string::npos)
        << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;

    // A moving collider's keys are checked like every other key, before anything is written.
    test::write_text(dir / "keys.json",
                     R"({"type": "cloth", "frames": 3, "cloth": {"grid": [5, 5]},
        "colliders": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.2,
                       "keys": [{"t": 0}, {"t": 1, "centre": [1, 0, 0]}]}]})");
    r = test::mstamp_cli("simulate cloth " + (dir / "keys.json") + " --out " + (dir / "k"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("keys.json:/colliders/0/keys/1/centre: unknown key"), std::string::npos)
        << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "k/cloth.0001.ply"));

    test::write_text(dir / "zero.json", R"({"type": "cloth", "frames": 0})");
    r = test::mstamp_cli("simulate cloth " + (dir / "zero.json") + " --out " + (dir / "o"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("zero.json:/frames: must be in [1"), std::string::npos) << r.output;

    test::write_text(dir / "type.json", R"({"type": "smoke", "frames": 3})");
    r = test::mstamp_cli("simulate fluid " + (dir / "type.json") + " --out " + (dir / "o"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("type.json:/type: unknown scenario type 'smoke'"), std::string::npos)
        << r.output;

    // An output folder below a regular file can never be created, even by root.
    test::write_text(dir / "file", "x");
    r = test::mstamp_cli("simulate cloth " + wave + " --scale 0.1 --out " + (dir / "file/out"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("file/out"), std::string::npos) << r.output;

    r = test::mstamp_cli("simulate cloth " + wave + " --out " + (dir / "o") + " --scale 0");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("--scale must be > 0"), std::string::npos) << r.output;
    r = test::mstamp_cli("simulate cloth " + wave + " --out " + (dir / "o") + " --frames 0");
    EXPECT_EQ(r.code, 2);
    r = test::mstamp_cli("simulate cloth " + wave);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("missing --out"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "o/cloth.0001.ply"));
}

TEST(CliSimulate, OutputIsIdenticalForOneAndTwoThreads) {
    test::ScratchDir dir;
    const std::string config = kSims + "water_collide.json";
    for (const char* threads : {"1", "2"}) {
        const test::CliResult r =
            test::mstamp_cli("simulate fluid " + config + " --scale 0.3 --frames 6 --threads " +
                             threads + " --out " + (dir / threads));
        ASSERT_EQ(r.code, 0) << r.output;
    }
    for (int f = 1; f <= 6; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "/water.%04d.ply", f);
        std::ifstream a(dir / (std::string("1") + name), std::ios::binary),
            b(dir / (std::string("2") + name), std::ios::binary);
        const std::string sa((std::istreambuf_iterator<char>(a)), {}),
            sb((std::istreambuf_iterator<char>(b)), {});
        ASSERT_FALSE(sa.empty());
        EXPECT_EQ(sa, sb) << "frame " << f;
    }
}

}  // namespace
}  // namespace mstamp
