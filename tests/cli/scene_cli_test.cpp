// The scene forms of mstamp cluster and mstamp stamps, and scene-file errors.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "core/io/tracks_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

const std::string kScene = std::string(MSTAMP_SOURCE_DIR) + "/scenes/demo/butterflies.json";

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(SceneCli, ClusterThenStampsMatchesStampsInOneGo) {
    test::ScratchDir dir;
    test::CliResult r = test::mstamp_cli("cluster " + kScene + " --out " + (dir / "tracks.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    const core::Tracks tracks = core::read_tracks(dir / "tracks.json");
    EXPECT_EQ(tracks.first_frame, 1);
    EXPECT_EQ(tracks.last_frame, 12);
    ASSERT_FALSE(tracks.clusters.empty());
    // The layer selects P.y > 0.06: every cluster centre sits on a crest.
    for (const core::ClusterTrack& t : tracks.clusters)
        for (const core::ClusterSample& s : t.samples) EXPECT_GT(s.center.y, 0.06f) << t.id;

    r = test::mstamp_cli("stamps " + kScene + " --tracks " + (dir / "tracks.json") + " --out " + (dir / "a.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("stamps " + kScene + " --out " + (dir / "b.json") + " --threads 1");
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string a = slurp(dir / "a.json");
    EXPECT_EQ(a, slurp(dir / "b.json"));
    EXPECT_NE(a.find("\"brush\": \"butterfly\""), std::string::npos);
    EXPECT_NE(a.find("\"clip\": \"takeoff\""), std::string::npos);

    r = test::mstamp_cli("info " + (dir / "tracks.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("clusters   " + std::to_string(tracks.clusters.size()) + " "), std::string::npos) << r.output;
    r = test::mstamp_cli("info " + (dir / "a.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("layers     butterflies"), std::string::npos) << r.output;

    // Standalone form over the same tracks gives the same stamps.
    r = test::mstamp_cli("stamps --tracks " + (dir / "tracks.json") + " --shader " + std::string(MSTAMP_SOURCE_DIR) +
                         "/scenes/shaders/butterfly.lua --layer butterflies --brushes " +
                         std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes --out " + (dir / "c.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(a, slurp(dir / "c.json"));
}

TEST(SceneCli, SceneErrorsAreListedWithPointers) {
    test::ScratchDir dir;
    const std::string demo = std::string(MSTAMP_SOURCE_DIR) + "/scenes/demo/";
    test::write_text(dir / "bad.json", R"({
        "format": "mstamp.scene/1",
        "frames": {"start": 10, "end": 2},
        "input": {"type": "mesh", "path": ")" + demo + R"(wave.####.ply"},
        "layers": [{"name": "b", "select": {"feature": "P.y", "gtt": 1},
                    "cluster": {"radius": -1, "tolerence": 0.3, "max_velocity": 1},
                    "brushes": {"butterfly": {"path": "missing.glb"}},
                    "shader": {"path": ")" + demo + R"(../shaders/butterfly.lua"}}]
    })");
    const test::CliResult r = test::mstamp_cli("cluster " + (dir / "bad.json") + " --out " + (dir / "t.json"));
    EXPECT_EQ(r.code, 2);
    for (const char* expected : {"bad.json:/frames: frame range is reversed",
                                 "bad.json:/layers/0/cluster/radius: must be > 0, got -1",
                                 "bad.json:/layers/0/cluster/tolerence: unknown key 'tolerence' (did you mean 'tolerance'?)",
                                 "bad.json:/layers/0/brushes/butterfly/path: no such file",
                                 "bad.json:/layers/0/select/gtt"})
        EXPECT_NE(r.output.find(expected), std::string::npos) << expected << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "t.json"));
}

TEST(SceneCli, BrokenShaderStopsTheRunAndWritesNothing) {
    test::ScratchDir dir;
    const std::string demo = std::string(MSTAMP_SOURCE_DIR) + "/scenes/demo/";
    test::write_text(dir / "broken.lua", "function shade(cluster, stamp)\n  stamp.brush = \"butterfly\"\n"
                                         "  stamp.scale = \"big\"\nend\n");
    test::write_text(dir / "s.json", R"({"format": "mstamp.scene/1", "frames": {"start": 1, "end": 12},
        "input": {"type": "mesh", "path": ")" + demo + R"(wave.####.ply"},
        "layers": [{"name": "b", "select": {"feature": "P.y", "gt": 0.06},
                    "cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3},
                    "brushes": {"butterfly": {"path": ")" + demo + R"(../brushes/butterfly.glb"}},
                    "shader": {"path": "broken.lua"}}]})");
    const test::CliResult r = test::mstamp_cli("stamps " + (dir / "s.json") + " --out " + (dir / "st.json"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("broken.lua:3:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("(layer b, cluster 0, frame"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "st.json"));
}

TEST(SceneCli, ShaderParamsReachTheScriptReadOnly) {
    test::ScratchDir dir;
    const std::string demo = std::string(MSTAMP_SOURCE_DIR) + "/scenes/demo/";
    test::write_text(dir / "sized.lua", "function shade(cluster, stamp)\n  stamp.brush = params.brush\n"
                                        "  stamp.scale = params.size\n  stamp.visible = params.show\nend\n");
    test::write_text(dir / "writes.lua", "function shade(cluster, stamp)\n  params.size = 2\nend\n");
    auto scene = [&](const std::string& shader, const std::string& params) {
        return R"({"format": "mstamp.scene/1", "frames": {"start": 1, "end": 12},
        "input": {"type": "mesh", "path": ")" + demo + R"(wave.####.ply"},
        "layers": [{"name": "b", "select": {"feature": "P.y", "gt": 0.06},
                    "cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3},
                    "brushes": {"butterfly": {"path": ")" + demo + R"(../brushes/butterfly.glb"}},
                    "shader": {"path": ")" + shader + R"(", "params": )" + params + "}}]}";
    };
    test::write_text(dir / "a.json", scene("sized.lua", R"({"brush": "butterfly", "size": 0.5, "show": true})"));
    test::CliResult r = test::mstamp_cli("stamps " + (dir / "a.json") + " --out " + (dir / "a.stamps.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string a = slurp(dir / "a.stamps.json");
    EXPECT_NE(a.find("\"scale\": [0.5, 0.5, 0.5]"), std::string::npos);
    EXPECT_EQ(a.find("\"scale\": [1, 1, 1]"), std::string::npos);

    test::write_text(dir / "b.json", scene("writes.lua", R"({"size": 1})"));
    r = test::mstamp_cli("stamps " + (dir / "b.json") + " --out " + (dir / "b.stamps.json"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("writes.lua:2:"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "b.stamps.json"));

    test::write_text(dir / "c.json", scene("sized.lua", R"({"size": [1, 2]})"));
    r = test::mstamp_cli("stamps " + (dir / "c.json") + " --out " + (dir / "c.stamps.json"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("c.json:/layers/0/shader/params/size: a shader parameter must be"), std::string::npos)
        << r.output;
}

TEST(SceneCli, SimulateBlockRunsOnceIntoTheCache) {
    test::ScratchDir dir;
    const std::string src = std::string(MSTAMP_SOURCE_DIR) + "/scenes/";
    test::write_text(dir / "sim.json", R"({"format": "mstamp.scene/1", "frames": {"start": 1, "end": 6},
        "input": {"type": "mesh", "simulate": {"kind": "cloth", "config": ")" + src + R"(sims/cloth_wave.json",
                                               "scale": 0.1, "cache": "cache/wave"}},
        "layers": [{"name": "b", "cluster": {"radius": 0.3, "tolerance": 0.3, "max_velocity": 3},
                    "brushes": {"butterfly": {"path": ")" + src + R"(brushes/butterfly.glb"}},
                    "shader": {"path": ")" + src + R"(shaders/butterfly.lua"}}]})");
    test::CliResult r = test::mstamp_cli("cluster " + (dir / "sim.json") + " --out " + (dir / "t.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("simulated"), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::exists(dir / "cache/wave/cloth.0006.ply"));
    EXPECT_GT(core::read_tracks(dir / "t.json").clusters.size(), 0u);
    r = test::mstamp_cli("stamps " + (dir / "sim.json") + " --out " + (dir / "s.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("simulated"), std::string::npos) << "the cache is reused: " << r.output;
}

}  // namespace
}  // namespace mstamp
