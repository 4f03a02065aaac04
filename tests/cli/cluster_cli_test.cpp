// mstamp cluster from the command line: outputs, labels, determinism and bad parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "core/atomic_file.h"
#include "core/frame.h"
#include "core/io/ply_io.h"
#include "core/io/tracks_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

/// Two blobs drifting apart, as a PLY sequence blobs.0001.ply .. blobs.0008.ply (velocities
/// derived).
std::string write_blobs(const test::ScratchDir& dir, bool empty = false) {
    for (int f = 1; f <= 8; ++f) {
        core::Frame frame;
        frame.frame = f;
        std::vector<float> heat;
        for (int b = 0; b < 2 && !empty; ++b)
            for (int i = 0; i < 150; ++i) {
                const float x = float(2 * ((i * 37) % 101) / 101.0 - 1),
                            y = float(2 * ((i * 53) % 97) / 97.0 - 1),
                            z = float(2 * ((i * 71) % 89) / 89.0 - 1);
                const float s = 0.6f / std::max(1.0f, std::sqrt(x * x + y * y + z * z));
                frame.positions.push_back(
                    {x * s + (b ? 4.0f : -4.0f) + 0.05f * float(f) * (b ? 1.0f : -1.0f), y * s,
                     z * s});
                heat.push_back(float(b));
            }
        if (!empty) frame.set_attribute("heat", heat);
        char name[32];
        std::snprintf(name, sizeof name, "blobs.%04d.ply", f);
        core::write_ply(dir / name, frame);
    }
    return "'" + (dir / "blobs.####.ply") + "'";
}

TEST(ClusterCli, WritesTracksLabelsAndASummary) {
    test::ScratchDir dir;
    const std::string input = write_blobs(dir);
    const test::CliResult r = test::mstamp_cli(
        "cluster --input " + input + " --radius 0.7 --tolerance 0.3 --max-velocity 5 --out " +
        (dir / "tracks.json") + " --labels " + (dir / "labels"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(
        r.output.find(
            "2 clusters over frames 1-8: 0 births, 0 deaths, 0 splits, 0 merges, mean radius"),
        std::string::npos)
        << r.output;
    const core::Tracks tracks = core::read_tracks(dir / "tracks.json");
    ASSERT_EQ(tracks.clusters.size(), 2u);
    // Samples average speed and age, and every attribute of the input.
    EXPECT_EQ(tracks.feature_names, (std::vector<std::string>{"speed", "age", "heat"}));
    const size_t heat = 2;
    for (const core::ClusterTrack& t : tracks.clusters) {
        EXPECT_EQ(t.birth, 1);
        EXPECT_EQ(t.death, 8);
        EXPECT_EQ(t.samples[0].count, 150);
        EXPECT_FLOAT_EQ(t.samples[0].features[heat], t.samples[0].center.x > 0 ? 1.0f : 0.0f);
    }
    for (int f = 1; f <= 8; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "labels/labels.%04d.ply", f);
        const core::Frame labels = core::read_ply(dir / name);
        ASSERT_EQ(labels.size(), 300u);
        const core::Attribute* cluster = labels.attribute("cluster");
        ASSERT_NE(cluster, nullptr);
        for (size_t i = 0; i < 300; ++i) {
            const int id = int(cluster->values[i]);
            ASSERT_TRUE(id == 0 || id == 1);
            EXPECT_EQ(tracks.clusters[size_t(id)].samples[0].center.x > 0,
                      labels.positions[i].x > 0);
        }
    }
}

TEST(ClusterCli, SameBytesForOneAndTwoThreads) {
    test::ScratchDir dir;
    const std::string input = write_blobs(dir);
    const std::string common =
        "cluster --input " + input + " --radius 0.4 --tolerance 0.4 --max-velocity 5 ";
    ASSERT_EQ(test::mstamp_cli(common + "--threads 1 --out " + (dir / "one.json")).code, 0);
    ASSERT_EQ(test::mstamp_cli(common + "--threads 2 --out " + (dir / "two.json")).code, 0);
    EXPECT_EQ(core::read_file(dir / "one.json"), core::read_file(dir / "two.json"));
}

// Frames are read ahead of the clustering on another thread; a broken frame must still stop
// the run where it did when frames were read one by one: frame 4's velocities need frame 5,
// so labels of frames 1-3 are written, then the error names frame 5's file, at any thread count.
TEST(ClusterCli, ABrokenFrameStopsTheRunAtItsPlaceAtAnyThreadCount) {
    for (const char* threads : {"1", "2"}) {
        test::ScratchDir dir;
        const std::string input = write_blobs(dir);
        const std::string broken = dir / "blobs.0005.ply";
        std::filesystem::resize_file(broken, std::filesystem::file_size(broken) - 100);
        const test::CliResult r = test::mstamp_cli(
            "cluster --input " + input + " --radius 0.7 --tolerance 0.3 --max-velocity 5 --threads " +
            threads + " --out " + (dir / "tracks.json") + " --labels " + (dir / "labels"));
        EXPECT_EQ(r.code, 2) << threads << " threads: " << r.output;
        EXPECT_NE(r.output.find(broken + ": header declares 300 vertices, file ends after"),
                  std::string::npos)
            << r.output;
        for (int f = 1; f <= 8; ++f)
            EXPECT_EQ(std::filesystem::exists(dir / ("labels/labels.000" + std::to_string(f) + ".ply")),
                      f <= 3)
                << threads << " threads, frame " << f;
        EXPECT_FALSE(std::filesystem::exists(dir / "tracks.json"));
    }
}

TEST(ClusterCli, BadParametersExitTwoWithAMessage) {
    test::ScratchDir dir;
    const std::string input = write_blobs(dir);
    const std::string out = " --out " + (dir / "t.json");
    auto run = [&](const std::string& params) {
        return test::mstamp_cli("cluster --input " + input + " " + params + out);
    };
    struct Case {
        std::string params, message;
    };
    for (const Case& c : std::vector<Case>{
             {"--radius 0 --tolerance 0.3 --max-velocity 5",
              "mstamp cluster: radius must be > 0, got 0"},
             {"--radius -1 --tolerance 0.3 --max-velocity 5", "radius must be > 0, got -1"},
             {"--radius 1 --tolerance 1 --max-velocity 5", "tolerance must be in [0, 1), got 1"},
             {"--radius 1 --tolerance -0.1 --max-velocity 5",
              "tolerance must be in [0, 1), got -0.1"},
             {"--radius 1 --tolerance 0.3 --max-velocity 0", "max velocity must be > 0, got 0"},
             {"--radius 1 --tolerance 0.3", "missing --max-velocity"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --velocity fast",
              "--velocity expects points or cluster"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --min-points 0",
              "min points must be >= 1"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --bogus 2", "unknown option --bogus"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --grace -1",
              "--grace must be >= 0 frames"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --select-exit 'heat>0'",
              "--select-exit needs --select"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --hold 2", "--hold needs --select"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --select 'heat>0' --hold -1",
              "--hold must be >= 0 frames"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --select 'heat>0' --select-exit 'heat>'",
              "--select-exit"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --max-velocity-spread -1",
              "--max-velocity-spread must be > 0 units/s"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --max-velocity-spread 0",
              "--max-velocity-spread must be > 0 units/s"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --max-velocity-spread inf",
              "--max-velocity-spread expects a number, got 'inf'"},
             {"--radius 1 --tolerance 0.3 --max-velocity 5 --max-velocity-spread nan",
              "--max-velocity-spread expects a number, got 'nan'"},
         }) {
        const test::CliResult r = run(c.params);
        EXPECT_EQ(r.code, 2) << c.params << ": " << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "t.json"));
    const test::CliResult scene = test::mstamp_cli("cluster shot.json --out " + (dir / "t.json"));
    EXPECT_EQ(scene.code, 2);
    EXPECT_NE(scene.output.find("shot.json: no such file"), std::string::npos) << scene.output;
    const test::CliResult missing =
        test::mstamp_cli("cluster --input '" + (dir / "none.####.ply") +
                         "' --radius 1 --tolerance 0.3 --max-velocity 5" + out);
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.output.find("none.####.ply: no files match"), std::string::npos)
        << missing.output;
}

TEST(ClusterCli, VelocitySpreadBoundIsRecordedAndNeedsVelocities) {
    test::ScratchDir dir;
    const std::string input = write_blobs(dir);
    // The blobs move rigidly (derived velocities): the bound changes nothing but the record.
    const std::string params = " --radius 0.7 --tolerance 0.3 --max-velocity 5";
    const test::CliResult r =
        test::mstamp_cli("cluster --input " + input + params + " --max-velocity-spread 0.5 --out " +
                         (dir / "tracks.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    const core::Tracks tracks = core::read_tracks(dir / "tracks.json");
    ASSERT_TRUE(tracks.params.max_velocity_spread.has_value());
    EXPECT_EQ(*tracks.params.max_velocity_spread, 0.5);
    EXPECT_EQ(tracks.clusters.size(), 2u);

    // One frame without a velocity attribute: nothing to derive velocities from.
    core::Frame frame;
    for (int i = 0; i < 50; ++i)
        frame.positions.push_back({0.01f * float(i), 0.02f * float(i % 7), 0.0f});
    core::write_ply(dir / "still.ply", frame);
    const test::CliResult still =
        test::mstamp_cli("cluster --input " + (dir / "still.ply") + params +
                         " --max-velocity-spread 0.5 --out " + (dir / "still.json"));
    EXPECT_EQ(still.code, 2) << still.output;
    EXPECT_NE(still.output.find("still.ply"), std::string::npos) << still.output;
    EXPECT_NE(still.output.find("the frame has no velocities"), std::string::npos)
        << still.output;
    EXPECT_EQ(std::count(still.output.begin(), still.output.end(), '\n'), 1) << still.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "still.json"));
    // Without the bound the same frame clusters (its velocities are zero).
    EXPECT_EQ(test::mstamp_cli("cluster --input " + (dir / "still.ply") + params + " --out " +
                               (dir / "still.json"))
                  .code,
              0);
}

TEST(ClusterCli, RadiusInPixelsOfASceneCamera) {
    test::ScratchDir dir;
    const std::string input = write_blobs(dir);
    const std::string camera = std::string(MSTAMP_SOURCE_DIR) + "/scenes/shots/collide.json";
    const test::CliResult r = test::mstamp_cli(
        "cluster --input " + input + " --radius-px 40 --camera '" + camera +
        "' --tolerance 0.3 --max-velocity 5 --out " + (dir / "tracks.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    const core::Tracks tracks = core::read_tracks(dir / "tracks.json");
    ASSERT_TRUE(tracks.params.screen.has_value());
    EXPECT_EQ(tracks.params.screen->image_height, 270);  // collide's render.resolution
    EXPECT_EQ(tracks.params.radius, 40.0);  // pixels: the blobs (radius 0.6 at depth 4.65) are 45
    ASSERT_EQ(tracks.clusters.size(), 2u);
    for (const core::ClusterTrack& t : tracks.clusters)
        for (const core::ClusterSample& s : t.samples) {
            EXPECT_GE(s.screen_radius, 40.0f * 0.7f * 0.99999f);
            EXPECT_LE(s.screen_radius, 40.0f * 1.3f * 1.00001f);
            EXPECT_GT(s.depth, 4.0f);  // the camera stands 4.4 in front of the blobs' plane
        }

    const std::string base = "cluster --input " + input + " --tolerance 0.3 --max-velocity 5";
    const std::string out = " --out " + (dir / "bad.json");
    test::write_text(dir / "norender.json",
                     R"({"format": "mstamp.scene/1", "frames": {"start": 1, "end": 8},
        "input": {"type": "particles", "path": "blobs.####.ply"},
        "layers": [{"name": "a", "cluster": {"radius": 0.7, "max_velocity": 5},
                    "brushes": {"fish": {"path": ")" +
                         std::string(MSTAMP_SOURCE_DIR) + R"(/scenes/brushes/fish.glb"}},
                    "shader": {"path": ")" +
                         std::string(MSTAMP_SOURCE_DIR) + R"(/scenes/shaders/fish.lua"}}]})");
    struct Case {
        std::string params, message;
    };
    for (const Case& c : std::vector<Case>{
             {" --radius-px 30", "--radius-px needs --camera SCENE.json"},
             {" --radius 1 --radius-px 30 --camera '" + camera + "'",
              "give either --radius or --radius-px, not both"},
             {" --radius 1 --camera '" + camera + "'", "--camera needs --radius-px"},
             {" --radius-px -2 --camera '" + camera + "'", "radius must be > 0, got -2"},
             {" --radius-px 30 --camera '" + (dir / "none.json") + "'", "none.json"},
             {" --radius-px 30 --camera '" + (dir / "norender.json") + "'",
              "norender.json: --camera: the scene has no 'render' section"},
         }) {
        const test::CliResult bad = test::mstamp_cli(base + c.params + out);
        EXPECT_EQ(bad.code, 2) << c.params << ": " << bad.output;
        EXPECT_NE(bad.output.find(c.message), std::string::npos) << bad.output;
        EXPECT_EQ(std::count(bad.output.begin(), bad.output.end(), '\n'), 1) << bad.output;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.json"));
}

/// One blob whose attribute `w` flickers around 0.5 (0.6 on odd frames, 0.4 on even ones).
std::string write_flickering_blob(const test::ScratchDir& dir) {
    for (int f = 1; f <= 12; ++f) {
        core::Frame frame;
        frame.frame = f;
        std::vector<float> w;
        for (int i = 0; i < 200; ++i) {
            const float x = float(2 * ((i * 37) % 101) / 101.0 - 1),
                        y = float(2 * ((i * 53) % 97) / 97.0 - 1),
                        z = float(2 * ((i * 71) % 89) / 89.0 - 1);
            const float s = 0.6f / std::max(1.0f, std::sqrt(x * x + y * y + z * z));
            frame.positions.push_back({x * s + 0.03f * float(f), y * s, z * s});
            w.push_back(f % 2 ? 0.6f : 0.4f);
        }
        frame.set_attribute("w", w);
        char name[32];
        std::snprintf(name, sizeof name, "blob.%04d.ply", f);
        core::write_ply(dir / name, frame);
    }
    return "'" + (dir / "blob.####.ply") + "'";
}

TEST(ClusterCli, HysteresisAndGraceKeepOneClusterThroughAFlicker) {
    test::ScratchDir dir;
    const std::string common = "cluster --input " + write_flickering_blob(dir) +
                               " --radius 0.6 --tolerance 0.3 --max-velocity 5 --select 'w>0.5' ";
    auto clusters = [&](const std::string& extra) {
        const test::CliResult r = test::mstamp_cli(common + extra + " --out " + (dir / "t.json"));
        EXPECT_EQ(r.code, 0) << r.output;
        return core::read_tracks(dir / "t.json");
    };
    // Plain: the blob is selected on odd frames only, so every cluster lives one frame.
    const core::Tracks plain = clusters("");
    EXPECT_EQ(plain.clusters.size(), 6u);
    // A looser exit rule, or a hold of one frame, keeps the blob selected throughout.
    for (const char* extra : {"--select-exit 'w>0.3'", "--hold 1"}) {
        const core::Tracks held = clusters(extra);
        ASSERT_EQ(held.clusters.size(), 1u) << extra;
        EXPECT_EQ(held.clusters[0].birth, 1);
        EXPECT_EQ(held.clusters[0].death, 12);
        for (const core::ClusterSample& s : held.clusters[0].samples)
            EXPECT_EQ(s.count, 200) << extra;
    }
    // Grace keeps the id through the unselected frames, in grace samples without points.
    const core::Tracks graced = clusters("--grace 1");
    ASSERT_EQ(graced.clusters.size(), 1u);
    EXPECT_EQ(graced.params.grace, 1);
    for (const core::ClusterSample& s : graced.clusters[0].samples) {
        EXPECT_EQ(s.grace, s.frame % 2 == 0) << s.frame;
        EXPECT_EQ(s.count, s.grace ? 0 : 200);
    }
    EXPECT_NE(core::read_file(dir / "t.json").find("\"grace\": true"), std::string::npos);
}

TEST(ClusterCli, AllFramesEmptyIsAnError) {
    test::ScratchDir dir;
    const std::string input = write_blobs(dir, true);
    const test::CliResult r =
        test::mstamp_cli("cluster --input " + input +
                         " --radius 1 --tolerance 0.3 --max-velocity 5 --out " + (dir / "t.json"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("no point is selected in any frame"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mstamp
