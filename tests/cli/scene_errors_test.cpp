// Bad scene files: every error listed at once with file and JSON pointer, exit code 2 and
// nothing rendered; warnings (unused shader parameter, unused material) leave the exit code 0.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

namespace fs = std::filesystem;

const std::string kScenes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/";

size_t count_of(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

// A render scene over the demo wave; `layer` and `render` are spliced in as JSON members.
std::string scene_text(const std::string& frames, const std::string& layer, const std::string& render) {
    return R"({"format": "mstamp.scene/1", "frames": )" + frames + R"(,
        "input": {"type": "mesh", "path": ")" + kScenes + R"(demo/wave.####.ply"},
        "layers": [{"name": "b", "select": {"feature": "P.y", "gt": 0.06},)" + layer + R"(}],
        "render": {"camera": {"position": [0, 1.6, 3.2], "look_at": [0, 0, 0]},)" + render + "}}";
}

TEST(SceneErrors, WrongShapesAndHugeNumbersAreErrorsNotSurprises) {
    test::ScratchDir dir;
    test::write_text(dir / "shapes.json", R"({"format": "mstamp.scene/1", "frames": 5,
        "input": {"type": "mesh", "path": ")" + kScenes + R"(demo/wave.####.ply"},
        "layers": [{"name": "b", "cluster": 3, "brushes": {}, "shader": "x.lua"}],
        "render": {"camera": {"position": [0, 1, 3]}, "samples": 1e12, "resolution": [1e12, 18],
                   "set": [{"type": "file", "scale": 2}, {"type": "colliders"}]}})");
    const test::CliResult r = test::mstamp_cli("render " + (dir / "shapes.json"));
    EXPECT_EQ(r.code, 2) << r.output;
    for (const std::string& e : {std::string("shapes.json:/frames: must be an object, got number"),
                                 std::string("shapes.json:/layers/0/cluster: must be an object, got number"),
                                 std::string("shapes.json:/layers/0/shader: must be an object, got string"),
                                 std::string("shapes.json:/render/samples: must be an integer between"),
                                 std::string("shapes.json:/render/resolution: must be two whole numbers"),
                                 std::string("shapes.json:/render/set/0: missing key 'path'"),
                                 std::string("shapes.json:/render/set/1/type: 'colliders' draws the "
                                             "moving colliders of 'input.simulate'")})
        EXPECT_EQ(count_of(r.output, e), 1u) << e << "\n" << r.output;
    EXPECT_EQ(r.output.find("unknown key 'scale'"), std::string::npos) << r.output;
}

TEST(SceneErrors, EveryErrorIsListedAtOnceAndNothingIsRendered) {
    test::ScratchDir dir;
    test::write_text(dir / "bad.json", scene_text(
        R"({"start": 10, "end": 2, "fps": "fast"})",
        R"("cluster": {"radius": -0.2, "tolerence": 0.3, "max_velocity": 3},
           "brushes": {"butterfly": {"path": "missing.glb"}, "coil": {"procedural": "sprng"},
                       "both": {"path": "x.glb", "procedural": "spring"}},
           "shader": {"path": "nowhere.lua"})",
        R"("resolution": [0, 18],
           "materials": {"cloth": {"base_color": [0.8, 0.2, 0.2]}},
           "base": {"material": "clth"},
           "set": [{"type": "sphere", "radius": -1, "material": "cloth"}],
           "aovs": ["albdo", "Z"])"));
    const std::vector<std::string> expected = {
        "bad.json:/frames/fps: must be a number, got a string",
        "bad.json:/frames: frame range is reversed: end 2 < start 10",
        "bad.json:/layers/0/cluster/radius: must be > 0, got -0.2",
        "bad.json:/layers/0/cluster/tolerence: unknown key 'tolerence' (did you mean 'tolerance'?)",
        "bad.json:/layers/0/brushes/butterfly/path: no such file: " + (dir / "missing.glb"),
        "bad.json:/layers/0/brushes/coil/procedural: unknown value 'sprng' (did you mean "
        "'spring'?)",
        "bad.json:/layers/0/brushes/both: give either 'path' or 'procedural', not both",
        "bad.json:/layers/0/shader/path: no such file: " + (dir / "nowhere.lua"),
        "bad.json:/render/resolution: must be two whole numbers, each in [1, 16384], at most "
        "33554432 pixels in all",
        "bad.json:/render/base/material: no material named 'clth' (did you mean 'cloth'?)",
        "bad.json:/render/set/0/radius: must be > 0, got -1",
        "bad.json:/render/aovs/0: unknown AOV 'albdo' (did you mean 'albedo'?)",
    };
    // Every scene command checks the whole file, render section included, before it runs.
    for (const std::string& command : {"render " + (dir / "bad.json"),
                                      "render " + (dir / "bad.json") + " --out " + (dir / "frames"),
                                      "stamps " + (dir / "bad.json") + " --out " + (dir / "s.json"),
                                      "cluster " + (dir / "bad.json") + " --out " + (dir / "t.json")}) {
        const test::CliResult r = test::mstamp_cli(command);
        EXPECT_EQ(r.code, 2) << command << "\n" << r.output;
        for (const std::string& e : expected) EXPECT_EQ(count_of(r.output, e), 1u) << e << "\n" << r.output;
        // One line per error, nothing else: no clustering, shading or rendering started.
        EXPECT_EQ(count_of(r.output, "\n"), expected.size()) << r.output;
    }
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_FALSE(fs::exists(dir / "frames"));
    EXPECT_FALSE(fs::exists(dir / "s.json"));
    EXPECT_FALSE(fs::exists(dir / "t.json"));
}

TEST(SceneErrors, HeldSelectionsAndGraceAreChecked) {
    test::ScratchDir dir;
    test::write_text(dir / "score.lua", "function score(p) return p[\"P.y\"] * 10 end\n");
    auto layer = [&](const std::string& name, const std::string& select,
                     const std::string& cluster_extra) {
        return R"({"name": ")" + name + R"(", "select": )" + select +
               R"(, "cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3)" +
               cluster_extra + R"(},
                 "brushes": {"butterfly": {"path": ")" +
               kScenes + R"(brushes/butterfly.glb"}},
                 "shader": {"path": ")" +
               kScenes + R"(shaders/butterfly.lua"}})";
    };
    test::write_text(
        dir / "held.json",
        R"({"format": "mstamp.scene/1", "frames": {"start": 1, "end": 12},
        "input": {"type": "mesh", "path": ")" +
            kScenes + R"(demo/wave.####.ply"},
        "layers": [)" +
            layer("a", R"({"enter": {"feature": "P.y", "gt": 0.06}})", "") + "," +
            layer(
                "b",
                R"({"enter": {"feature": "P.y", "gt": 0.06}, "exit": {"feature": "P.y", "gtt": 0}, "hold": -2})",
                R"(, "grace": -1)") +
            "," +
            layer(
                "c",
                R"({"enter": {"score": {"path": "score.lua", "exit_threshold": "low"}}, "exit": {"feature": "P.y", "gt": 0}})",
                R"(, "grace": 2.5)") +
            "," + layer("d", R"({"feature": "P.y", "gt": 0.06})", R"(, "max_velocity_spread": -0.5)") +
            "," + layer("e", R"({"feature": "P.y", "gt": 0.06})", R"(, "max_velocity_spread": "fast")") +
            "," + layer("f", R"({"feature": "P.y", "gt": 0.06})", R"(, "radius_px": 12)") +
            "," +
            R"({"name": "g", "cluster": {"radius_px": -3, "max_velocity": 3},
                 "brushes": {"butterfly": {"path": ")" + kScenes + R"(brushes/butterfly.glb"}},
                 "shader": {"path": ")" + kScenes + R"(shaders/butterfly.lua"}})" +
            "]}");
    const test::CliResult r =
        test::mstamp_cli("cluster " + (dir / "held.json") + " --out " + (dir / "t.json"));
    EXPECT_EQ(r.code, 2) << r.output;
    for (const std::string& e :
         {std::string(
              "held.json:/layers/0/select: 'enter' needs 'exit' (a rule), 'hold' (frames) or both"),
          std::string("held.json:/layers/1/select/exit"),
          std::string("held.json:/layers/1/select/hold: must be >= 0 frames"),
          std::string("held.json:/layers/1/cluster/grace: must be >= 0 frames"),
          std::string("held.json:/layers/2/select/enter/score/exit_threshold: must be a number"),
          std::string(
              "held.json:/layers/2/select/exit: a score selection exits by its 'exit_threshold'"),
          std::string("held.json:/layers/2/cluster/grace: must be an integer"),
          std::string("held.json:/layers/3/cluster/max_velocity_spread: must be > 0 units/s, got -0.5"),
          std::string("held.json:/layers/4/cluster/max_velocity_spread: must be a number"),
          std::string("held.json:/layers/5/cluster/radius_px: give either 'radius' (scene units) or "
                      "'radius_px' (pixels), not both"),
          std::string("held.json:/layers/6/cluster/radius_px: must be > 0, got -3")})
        EXPECT_EQ(count_of(r.output, e), 1u) << e << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir / "t.json"));

    // Written well, the same shapes load and cluster.
    test::write_text(
        dir / "good.json",
        R"({"format": "mstamp.scene/1", "frames": {"start": 1, "end": 12},
        "input": {"type": "mesh", "path": ")" +
            kScenes + R"(demo/wave.####.ply"},
        "layers": [)" +
            layer(
                "a",
                R"({"enter": {"feature": "P.y", "gt": 0.06}, "exit": {"feature": "P.y", "gt": 0.03}, "hold": 2})",
                R"(, "grace": 3)") +
            "," +
            layer(
                "b",
                R"({"enter": {"score": {"path": "score.lua", "threshold": 0.5, "exit_threshold": 0.2}}, "hold": 1})",
                R"(, "max_velocity_spread": 0.8)") +
            "]}");
    const test::CliResult ok =
        test::mstamp_cli("cluster " + (dir / "good.json") + " --out " + (dir / "t.json"));
    EXPECT_EQ(ok.code, 0) << ok.output;
    EXPECT_TRUE(fs::exists(dir / "t.a.json"));
    EXPECT_TRUE(fs::exists(dir / "t.b.json"));

    // A radius in pixels needs the render camera: this scene has no render section.
    const std::string px_layer = R"({"name": "a", "select": {"feature": "P.y", "gt": 0.06},
        "cluster": {"radius_px": 12, "tolerance": 0.3, "max_velocity": 3},
        "brushes": {"butterfly": {"path": ")" + kScenes + R"(brushes/butterfly.glb"}},
        "shader": {"path": ")" + kScenes + R"(shaders/butterfly.lua"}})";
    test::write_text(dir / "px.json", R"({"format": "mstamp.scene/1", "frames": {"start": 1, "end": 12},
        "input": {"type": "mesh", "path": ")" + kScenes + R"(demo/wave.####.ply"},
        "layers": [)" + px_layer + "]}");
    const test::CliResult px =
        test::mstamp_cli("cluster " + (dir / "px.json") + " --out " + (dir / "px_tracks.json"));
    EXPECT_EQ(px.code, 2) << px.output;
    EXPECT_EQ(count_of(px.output, "px.json:/layers/0/cluster/radius_px: a radius in pixels needs "
                                  "the scene's render camera"),
              1u)
        << px.output;
    EXPECT_FALSE(fs::exists(dir / "px_tracks.json"));
    // With one it clusters, radii in pixels of that camera.
    test::write_text(dir / "px_render.json",
                     scene_text(R"({"start": 1, "end": 12})",
                                R"("cluster": {"radius_px": 12, "tolerance": 0.3, "max_velocity": 3},
        "brushes": {"butterfly": {"path": ")" + kScenes + R"(brushes/butterfly.glb"}},
        "shader": {"path": ")" + kScenes + R"(shaders/butterfly.lua"})",
                                R"("resolution": [96, 54])"));
    const test::CliResult ok_px =
        test::mstamp_cli("cluster " + (dir / "px_render.json") + " --out " + (dir / "px_tracks.json"));
    EXPECT_EQ(ok_px.code, 0) << ok_px.output;
    std::ifstream in(dir / "px_tracks.json");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"camera\": {\"image_height\": 54"), std::string::npos);
    EXPECT_NE(text.find("\"screen_radius\": "), std::string::npos);
}

TEST(SceneErrors, AShaderNamingABrushTheLayerLacksStopsBeforeAnyFrame) {
    test::ScratchDir dir;
    test::write_text(dir / "moth.lua", "function shade(cluster, stamp)\n  stamp.brush = 'moth'\nend\n");
    test::write_text(dir / "s.json", scene_text(
        R"({"start": 1, "end": 12})",
        R"("cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3},
           "brushes": {"butterfly": {"path": ")" + kScenes + R"(brushes/butterfly.glb"}},
           "shader": {"path": "moth.lua"})",
        R"("output": "frames/s.####.exr")"));
    const test::CliResult r = test::mstamp_cli("render " + (dir / "s.json") + " --frames 1 --resolution 32x18 --spp 1");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("moth.lua:2: unknown brush 'moth' (the layer has: butterfly) (layer b, cluster 0, frame"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "frames"));
}

TEST(SceneErrors, UnreadShaderParamAndUnusedMaterialWarnButSucceed) {
    test::ScratchDir dir;
    // Reads params.size (in shade) and params.clip (at the top level), never params.speed.
    test::write_text(dir / "sized.lua", "local CLIP = params.clip\n"
                                        "function shade(cluster, stamp)\n  stamp.brush = 'butterfly'\n"
                                        "  stamp.scale = params.size\n  stamp:play(CLIP, {loop = true})\nend\n");
    test::write_text(dir / "w.json", scene_text(
        R"({"start": 1, "end": 12})",
        R"("cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3},
           "brushes": {"butterfly": {"path": ")" + kScenes + R"(brushes/butterfly.glb"}},
           "shader": {"path": "sized.lua", "params": {"size": 0.5, "speed": 2, "clip": "idle"}})",
        R"("materials": {"cloth": {"base_color": [0.8, 0.2, 0.2]}, "wood": {"type": "lambert"}},
           "base": {"material": "cloth"},
           "output": "frames/w.####.exr")"));
    const std::string param = "warning: " + (dir / "w.json") +
                              ":/layers/0/shader/params/speed: the shader never reads params.speed\n";
    const std::string material =
        "warning: " + (dir / "w.json") + ":/render/materials/wood: material 'wood' is not used by the base, the set or the stamps\n";

    test::CliResult r = test::mstamp_cli("render " + (dir / "w.json") + " --frames 1 --resolution 32x18 --spp 1");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(count_of(r.output, param), 1u) << r.output;
    EXPECT_EQ(count_of(r.output, material), 1u) << r.output;
    EXPECT_EQ(count_of(r.output, "warning: "), 2u) << r.output;
    EXPECT_TRUE(fs::exists(dir / "frames/w.0001.exr"));

    // The same warnings from the other scene commands, whatever the thread count.
    for (const char* threads : {"1", "2"}) {
        r = test::mstamp_cli("stamps " + (dir / "w.json") + " --out " + (dir / "s.json") + " --threads " + threads);
        ASSERT_EQ(r.code, 0) << r.output;
        EXPECT_EQ(count_of(r.output, param), 1u) << r.output;
        EXPECT_EQ(count_of(r.output, material), 1u) << r.output;
        EXPECT_EQ(count_of(r.output, "warning: "), 2u) << r.output;
    }
    r = test::mstamp_cli("prepare " + (dir / "w.json") + " --out " + (dir / "cache"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(count_of(r.output, param), 1u) << r.output;
    // Clustering runs no shader: only the loader's warning.
    r = test::mstamp_cli("cluster " + (dir / "w.json") + " --out " + (dir / "t.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(count_of(r.output, "warning: "), 1u) << r.output;
    EXPECT_EQ(count_of(r.output, material), 1u) << r.output;
}

TEST(SceneErrors, AdaptiveSamplingSettingsAreChecked) {
    test::ScratchDir dir;
    const std::string layer = R"("cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3},
        "brushes": {"spring": {"procedural": "spring"}}, "shader": {"path": ")" + kScenes + R"(shaders/spring.lua"})";
    test::write_text(dir / "a.json", scene_text("{\"start\": 1, \"end\": 2}", layer,
                                                R"("samples": 16, "noise_target": -0.1, "min_samples": 32)"));
    test::CliResult r = test::mstamp_cli("render " + (dir / "a.json") + " --out " + (dir / "frames"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_EQ(count_of(r.output, "a.json:/render/noise_target: must be >= 0, got -0.1"), 1u) << r.output;
    EXPECT_EQ(count_of(r.output, "a.json:/render/min_samples: must be in [0, samples]"), 1u) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "frames")) << r.output;

    test::write_text(dir / "b.json", scene_text("{\"start\": 1, \"end\": 1}", layer, R"("samples": 16)"));
    for (const char* bad : {"-1", "nan", "fast"}) {
        r = test::mstamp_cli("render " + (dir / "b.json") + " --noise-target " + bad + " --out " + (dir / "frames"));
        EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
        EXPECT_NE(r.output.find("mstamp render"), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("noise-target"), std::string::npos) << r.output;
        EXPECT_FALSE(std::filesystem::exists(dir / "frames")) << r.output;
    }
    // A good one renders, with the spp channel when asked for.
    test::write_text(dir / "c.json", scene_text("{\"start\": 1, \"end\": 1}", layer,
                                                R"("samples": 16, "resolution": [16, 9], "aovs": ["spp"])"));
    r = test::mstamp_cli("render " + (dir / "c.json") + " --noise-target 0.1 --out " + (dir / "frames"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("info " + (dir / "frames/c.0001.exr"));
    EXPECT_NE(r.output.find("spp"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("mstamp:noise_target"), std::string::npos) << r.output;
}

TEST(SceneErrors, SurfacingSettingsAreChecked) {
    test::ScratchDir dir;
    const std::string layer = R"("cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3},
        "brushes": {"spring": {"procedural": "spring"}}, "shader": {"path": ")" + kScenes + R"(shaders/spring.lua"})";
    test::write_text(dir / "a.json",
                     scene_text("{\"start\": 1, \"end\": 2}", layer,
                                R"("base": {"mode": "surface", "radius": 0.05, "surfacing": "smoth", "search_radius": 0.02,
                                             "min_neighbours": -2})"));
    const test::CliResult r = test::mstamp_cli("render " + (dir / "a.json") + " --out " + (dir / "frames"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_EQ(count_of(r.output, "a.json:/render/base/surfacing: unknown value 'smoth' (did you mean 'smooth'?)"), 1u)
        << r.output;
    EXPECT_EQ(count_of(r.output, "a.json:/render/base/search_radius: must be at least the radius"), 1u) << r.output;
    EXPECT_EQ(count_of(r.output, "a.json:/render/base/min_neighbours: must be in [0, 1000]"), 1u) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "frames")) << r.output;
}

}  // namespace
}  // namespace mstamp
