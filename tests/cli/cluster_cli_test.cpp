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
