// mstamp render and mstamp prepare: frames, AOVs, --resume, determinism, and the write faults.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/image_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

namespace fs = std::filesystem;

const std::string kSource = MSTAMP_SOURCE_DIR;

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

/// The demo scene (12 frames of a wave with butterflies) with a tiny render section, written
/// into `dir`; `end` sets the last frame, `extra` adds render keys.
std::string write_scene(const test::ScratchDir& dir, int end = 12, const std::string& extra = "") {
    const std::string path = dir / "shot.json";
    test::write_text(path, R"({
  "format": "mstamp.scene/1",
  "frames": {"start": 1, "end": )" + std::to_string(end) + R"(, "fps": 24},
  "input": {"type": "mesh", "path": ")" + kSource + R"(/scenes/demo/wave.####.ply"},
  "layers": [{
    "name": "butterflies",
    "select": {"feature": "P.y", "gt": 0.06},
    "cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3.0, "velocity": "cluster"},
    "brushes": {"butterfly": {"path": ")" + kSource + R"(/scenes/brushes/butterfly.glb"}},
    "shader": {"path": ")" + kSource + R"(/scenes/shaders/butterfly.lua"}
  }],
  "render": {"resolution": [40, 24], "samples": 2,
    "camera": {"position": [0, 1.2, 2.5], "look_at": [0, 0, 0], "fov": 40},
    "materials": {"cloth": {"base_color": [0.8, 0.2, 0.2], "roughness": 0.7}},
    "base": {"mode": "mesh", "material": "cloth"},
    "aovs": ["Z", "stamp_id", "cluster_id", "brush", "crypto_stamp"],)" +
                               extra + R"(
    "output": "frames/shot.####.exr"}
})");
    return path;
}

TEST(RenderCli, WritesFramesWithTheirAovsAndResumeRendersOnlyMissingFrames) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir, 4);
    test::CliResult r = test::mstamp_cli("render " + scene + " --frames 1-3");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("rendered 3 frame(s), skipped 0"), std::string::npos) << r.output;
    for (int f = 1; f <= 3; ++f) ASSERT_TRUE(fs::exists(dir / ("frames/shot.000" + std::to_string(f) + ".exr")));
    EXPECT_FALSE(fs::exists(dir / "frames/shot.0004.exr"));

    // The channels the scene asked for, and stamps on the wave.
    const render::Image image = render::read_image(dir / "frames/shot.0002.exr");
    EXPECT_EQ(image.width, 40);
    EXPECT_EQ(image.height, 24);
    for (const char* c : {"R", "G", "B", "A", "Z", "stamp_id", "cluster_id", "brush", "CryptoStamp00.R"})
        EXPECT_GE(image.channel(c), 0) << c;
    for (const char* c : {"albedo.R", "N.X"}) EXPECT_LT(image.channel(c), 0) << c;
    int stamp_pixels = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) stamp_pixels += image.at(x, y, image.channel("stamp_id")) >= 0;
    EXPECT_GT(stamp_pixels, 0);

    const std::string one = slurp(dir / "frames/shot.0001.exr");
    const std::string two = slurp(dir / "frames/shot.0002.exr");
    const auto one_time = fs::last_write_time(dir / "frames/shot.0001.exr");
    fs::remove(dir / "frames/shot.0002.exr");
    r = test::mstamp_cli("render " + scene + " --frames 1-3 --resume");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("rendered 1 frame(s), skipped 2"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("frame 2 (1/1)"), std::string::npos) << r.output;
    EXPECT_EQ(fs::last_write_time(dir / "frames/shot.0001.exr"), one_time);  // untouched
    EXPECT_EQ(slurp(dir / "frames/shot.0001.exr"), one);
    EXPECT_EQ(slurp(dir / "frames/shot.0002.exr"), two);  // the same bytes again

    // A truncated frame is not complete: --resume renders it again.
    test::write_text(dir / "frames/shot.0003.exr", slurp(dir / "frames/shot.0003.exr").substr(0, 100));
    r = test::mstamp_cli("render " + scene + " --frames 1-3 --resume");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("rendered 1 frame(s), skipped 2"), std::string::npos) << r.output;
    EXPECT_NO_THROW(render::read_image(dir / "frames/shot.0003.exr"));
    EXPECT_FALSE(fs::exists(dir / "frames/shot.contact.png"));  // frame 4 is missing

    // The last frame completes the shot: a contact sheet of all four appears beside them.
    r = test::mstamp_cli("render " + scene + " --resume");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("rendered 1 frame(s), skipped 3"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("contact sheet: " + (dir / "frames/shot.contact.png")), std::string::npos) << r.output;
    const render::Image sheet = render::read_image(dir / "frames/shot.contact.png");
    EXPECT_GT(sheet.width, 2 * 40);  // four thumbnails of the 40-pixel frames (upscaled)
}

TEST(RenderCli, FramesAreIdenticalForAnyThreadCountAndWhenRenderedAlone) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    test::CliResult r = test::mstamp_cli("render " + scene + " --frames 4-6 --threads 1 --out " + (dir / "one"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("render " + scene + " --frames 4-6 --threads 2 --out " + (dir / "two"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("render " + scene + " --frames 5 --out " + (dir / "alone"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (int f = 4; f <= 6; ++f) {
        const std::string name = "shot.000" + std::to_string(f) + ".exr";
        ASSERT_TRUE(fs::exists(dir / ("one/" + name))) << name;
        EXPECT_EQ(slurp(dir / ("one/" + name)), slurp(dir / ("two/" + name))) << name;
    }
    EXPECT_EQ(slurp(dir / "one/shot.0005.exr"), slurp(dir / "alone/shot.0005.exr"));
}

TEST(RenderCli, MotionBlurKeyReachesTheRendererAndStaysDeterministic) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir, 12, R"( "motion_blur": {"shutter": [-0.5, 0.5]},)");
    test::CliResult r = test::mstamp_cli("render " + scene + " --frames 8 --out " + (dir / "blur"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("render " + scene + " --frames 8 --threads 1 --out " + (dir / "blur1"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("render " + scene + " --frames 8 --set /render/motion_blur=false --out " + (dir / "sharp"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(slurp(dir / "blur/shot.0008.exr"), slurp(dir / "blur1/shot.0008.exr"));
    // The sheet and the butterflies move: blurred beauty differs from the sharp one (the
    // renderer's tests check that a fast stamp smears and a still one stays sharp).
    const render::Image blur = render::read_image(dir / "blur/shot.0008.exr");
    const render::Image sharp = render::read_image(dir / "sharp/shot.0008.exr");
    double difference = 0;
    for (int y = 0; y < blur.height; ++y)
        for (int x = 0; x < blur.width; ++x)
            for (const char* c : {"R", "G", "B"})
                difference += std::abs(double(blur.at(x, y, blur.channel(c))) - double(sharp.at(x, y, sharp.channel(c))));
    EXPECT_GT(difference / (blur.width * blur.height), 1e-3);
}

TEST(RenderCli, AnimatedCameraInterpolatesItsKeysByFrame) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    // Keys at frames 1 and 3 either side of the still camera: frame 2 is exactly half way.
    const std::string keys =
        R"('/render/camera={"keys": [{"frame": 1, "position": [-1, 1.2, 2.5], "look_at": [-1, 0, 0], "fov": 40},)"
        R"( {"frame": 3, "position": [1, 1.2, 2.5], "look_at": [1, 0, 0], "fov": 40}]}')";
    test::CliResult r = test::mstamp_cli("render " + scene + " --frames 1-3 --set " + keys + " --out " + (dir / "moving"));
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string still =
        R"('/render/camera={"position": [0, 1.2, 2.5], "look_at": [0, 0, 0], "fov": 40}')";
    r = test::mstamp_cli("render " + scene + " --frames 2 --set " + still + " --out " + (dir / "still"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(slurp(dir / "moving/shot.0002.exr"), slurp(dir / "still/shot.0002.exr"));
    EXPECT_NE(slurp(dir / "moving/shot.0001.exr"), slurp(dir / "moving/shot.0003.exr"));
}

TEST(RenderCli, PreparedCacheRendersTheSameFramesAndNoticesAnEditedScene) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    test::CliResult r = test::mstamp_cli("prepare " + scene + " --out " + (dir / "cache"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* f : {"prepared.json", "stamps.json", "tracks.json", "scene.json"})
        EXPECT_TRUE(fs::exists(dir / ("cache/" + std::string(f)))) << f;
    r = test::mstamp_cli("render " + scene + " --from " + (dir / "cache") + " --frames 7-8 --out " + (dir / "a"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("clusters over"), std::string::npos) << "clustered again:\n" << r.output;
    r = test::mstamp_cli("render " + scene + " --frames 7-8 --out " + (dir / "b"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* name : {"shot.0007.exr", "shot.0008.exr"})
        EXPECT_EQ(slurp(dir / ("a/" + std::string(name))), slurp(dir / ("b/" + std::string(name)))) << name;

    write_scene(dir, 12, R"( "seed": 2,)");
    r = test::mstamp_cli("render " + scene + " --from " + (dir / "cache") + " --frames 7 --out " + (dir / "c"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("prepared from another version"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "c/shot.0007.exr"));
    r = test::mstamp_cli("render " + scene + " --from " + (dir / "nowhere") + " --frames 7");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("not a prepared cache"), std::string::npos) << r.output;
}

TEST(RenderCli, BadInputStopsBeforeAnyFrame) {
    test::ScratchDir dir;
    // The input has 12 frames; a scene asking for 15 names what is missing.
    std::string scene = write_scene(dir, 15);
    test::CliResult r = test::mstamp_cli("render " + scene);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("wave.####.ply"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("13"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "frames"));

    // A stamp naming a brush the scene does not have.
    scene = write_scene(dir);
    r = test::mstamp_cli("stamps " + scene + " --out " + (dir / "stamps.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    std::string stamps = slurp(dir / "stamps.json");
    const size_t at = stamps.find("\"butterfly\"", stamps.find("\"frame\": 3"));
    ASSERT_NE(at, std::string::npos);
    stamps.replace(at, 11, "\"moth\"");
    test::write_text(dir / "bad_stamps.json", stamps);
    r = test::mstamp_cli("render " + scene + " --stamps " + (dir / "bad_stamps.json") + " --frames 1-4");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(dir / "bad_stamps.json: /frames/"), std::string::npos) << r.output;
    EXPECT_NE(
        r.output.find(
            "/brush: brush 'moth' is not a brush of layer 'butterflies' (its brushes: butterfly)"),
        std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "frames"));  // checked before the first frame

    for (const std::string& args : {std::string(" --spp 0"), std::string(" --resolution 12"),
                                    std::string(" --resolution 0x5"), std::string(" --frames 5-2")}) {
        r = test::mstamp_cli("render " + scene + args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    }
    // --set overrides are checked like the file: a bad pointer or value is an error.
    r = test::mstamp_cli("render " + scene + " --set /nowhere/x=1");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("--set /nowhere/x=1: " + scene + " has nothing at /nowhere"), std::string::npos)
        << r.output;
    r = test::mstamp_cli("render " + scene + " --set /render/samples");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("must be POINTER=VALUE"), std::string::npos) << r.output;
    r = test::mstamp_cli("render " + scene + " --set /render/samples=-3");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(scene + ":/render/samples: must be in [1, 65536]"), std::string::npos)
        << r.output;

    r = test::mstamp_cli("render " + kSource + "/scenes/demo/butterflies.json");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("no 'render' section"), std::string::npos) << r.output;
}

TEST(RenderCli, SizesBeyondTheLimitsFailAtOnceBeforeAnyWork) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"render " + scene + " --resolution 100000x100000",
         "mstamp render: --resolution is 100000x100000: each side must be in [1, 16384] and the "
         "image at most "
         "33554432 pixels"},
        {"render " + scene + " --resolution 16384x16384", "--resolution is 16384x16384"},
        {"render " + scene + " --resolution 640by360",
         "--resolution must be WxH (e.g. 640x360), got '640by360'"},
        {"render " + scene + " --spp 0", "mstamp render: --spp must be in [1, 65536], got 0"},
        {"render " + scene + " --spp 100000", "--spp must be in [1, 65536], got 100000"},
        {"render " + scene + " --frames 5-40",
         "mstamp render: --frames 5-40 is outside the scene's frames 1-12"},
        {"render " + scene + " --frames 1-2000000000",
         "--frames 1-2000000000 spans more than 1000000 frames"},
        {"render " + scene + " --set '/render/resolution=[100000,100000]'",
         scene + ":/render/resolution: must be two whole numbers, each in [1, 16384]"},
        {"render " + scene + " --set /render/samples=70000",
         scene + ":/render/samples: must be in [1, 65536]"},
        {"cluster " + scene + " --frames 1-2000000000 --out " + (dir / "t.json"),
         "spans more than 1000000 frames"},
        {"turntable spring --resolution 20000x10 --out " + (dir / "tt"),
         "--resolution is 20000x10"},
        {"turntable spring --frames 0 --out " + (dir / "tt"),
         "--frames must be in [1, 1000000], got 0"},
        {"farm submit " + scene + " --chunk 2 --resolution 100000x100000 --dry-run",
         "--resolution is 100000x100000"},
        {"farm submit " + scene + " --chunk 2 --spp 0 --dry-run",
         "--spp must be in [1, 65536], got 0"},
        {"simulate cloth " + kSource + "/scenes/sims/cloth_wave.json --frames 5000000 --out " +
             (dir / "sim"),
         "--frames must be in [1, 1000000], got 5000000"},
    };
    for (const auto& [args, message] : cases) {
        const test::CliResult r = test::mstamp_cli(args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
        // Nothing ran: no clustering, no frame, no simulation.
        EXPECT_EQ(r.output.find("clusters over"), std::string::npos) << args << "\n" << r.output;
    }
    EXPECT_FALSE(fs::exists(dir / "frames"));
    EXPECT_FALSE(fs::exists(dir / "tt"));
    EXPECT_FALSE(fs::exists(dir / "sim"));
}

TEST(RenderCli, BadStampsAndTracksFilesFailBeforeAnyFrameNamingFileAndPointer) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir, 4);
    const std::string tracks = dir / "tracks.json", stamps = dir / "stamps.json",
                      bad = dir / "bad.json";
    test::CliResult r = test::mstamp_cli("cluster " + scene + " --out " + tracks);
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("stamps " + scene + " --tracks " + tracks + " --out " + stamps);
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json good = nlohmann::json::parse(slurp(stamps));
    // The first frame with a stamp, and the first with two.
    size_t one = 0, two = 0;
    while (one < good["frames"].size() && good["frames"][one]["stamps"].empty()) ++one;
    while (two < good["frames"].size() && good["frames"][two]["stamps"].size() < 2) ++two;
    ASSERT_LT(two, good["frames"].size()) << "the demo has frames with two butterflies";
    const std::string at = ": /frames/" + std::to_string(one) + "/stamps/0/";

    // Each broken stamps file: the render stops before its first frame, naming the place.
    auto broken = [&](const std::function<void(nlohmann::json&)>& edit) {
        nlohmann::json j = good;
        edit(j["frames"][one]["stamps"][0]);
        return j;
    };
    const std::vector<std::pair<nlohmann::json, std::string>> stamp_cases = {
        {broken([](auto& s) { s["opacity"] = -5; }), at + "opacity: must be in [0, 1]"},
        {broken([](auto& s) {
             s["scale"] = {1, 0, 1};
         }),
         at + "scale/1: must be > 0"},
        {broken([](auto& s) { s["position"][0] = 1e39; }), at + "position/0: must be finite"},
        {broken([](auto& s) {
             s["orientation"] = {1, 1, 0, 0};
         }),
         at + "orientation: must be a unit quaternion"},
        {broken([](auto& s) { s["brush"] = "moth"; }),
         at + "brush: brush 'moth' is not a brush of layer 'butterflies' (its brushes: butterfly)"},
        {broken([](auto& s) { s["clip"] = "dance"; }),
         at + "clip: brush 'butterfly' has no clip 'dance'"},
        {broken([](auto& s) { s["layer"] = "bees"; }),
         at + "layer: no layer 'bees' in the scene (its layers: butterflies)"},
        {broken([](auto& s) { s["params"]["wobble"] = 1; }),
         at + "params/wobble: brush 'butterfly' has no parameter 'wobble' (its parameters: stretch, taper, twist, "
              "bend, bend_axis)"},
        {broken([](auto& s) { s["params"]["bend"] = "far"; }), at + "params/bend: must be a number"},
        {broken([](auto& s) { s["morph"] = {{"smile", 1}}; }),
         at + "morph/smile: brush 'butterfly' has no morph target 'smile'"},
        {broken([](auto& s) { s["blend"] = {{"clip", "dance"}, {"clip_time", 0}, {"weight", 0.5}}; }),
         at + "blend/clip: brush 'butterfly' has no clip 'dance'"},
        {[&] {
             nlohmann::json j = good;
             j["frames"][two]["stamps"][1]["id"] = j["frames"][two]["stamps"][0]["id"];
             return j;
         }(),
         ": /frames/" + std::to_string(two) + "/stamps/1/id: stamp id"},
    };
    for (const auto& [json, message] : stamp_cases) {
        test::write_text(bad, json.dump());
        r = test::mstamp_cli("render " + scene + " --stamps " + bad + " --out " + (dir / "frames"));
        EXPECT_EQ(r.code, 2) << message << "\n" << r.output;
        EXPECT_NE(r.output.find(bad + message), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(dir / "frames")) << message;
    }
    // mstamp info reads stamps files with the same checks.
    test::write_text(bad, stamp_cases.front().first.dump());
    r = test::mstamp_cli("info " + bad);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(bad + at + "opacity: must be in [0, 1]"), std::string::npos)
        << r.output;

    // Broken tracks: the shaders and the render stop with the place.
    nlohmann::json broken_tracks = nlohmann::json::parse(slurp(tracks));
    broken_tracks["clusters"][0]["samples"][0]["radius"] = 1e40;
    test::write_text(bad, broken_tracks.dump());
    for (const std::string& args :
         {"stamps " + scene + " --tracks " + bad + " --out " + (dir / "s2.json"),
          "render " + scene + " --tracks " + bad + " --out " + (dir / "frames")}) {
        r = test::mstamp_cli(args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(bad + ":/clusters/0/samples/0/radius: must be finite"),
                  std::string::npos)
            << r.output;
    }
    EXPECT_FALSE(fs::exists(dir / "s2.json"));
    EXPECT_FALSE(fs::exists(dir / "frames"));
}

TEST(RenderCli, UnwritableFolderIsAnErrorAndLeavesNothing) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    fs::create_directories(dir / "locked");
    fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                        fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
    // Root ignores permission bits: run as nobody then.
    const std::string as = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
    fs::permissions(dir.path(), fs::perms::all);
    const std::string cmd = as + MSTAMP_BINARY + std::string(" render ") + scene + " --frames 1 --out " +
                            (dir / "locked") + " 2>&1";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) output.append(buf, n);
    const int status = ::pclose(pipe);
    if (as.size() && output.find("setpriv") != std::string::npos && output.find("mstamp") == std::string::npos)
        GTEST_SKIP() << "cannot drop root here: " << output;
    EXPECT_EQ(WEXITSTATUS(status), 2) << output;
    EXPECT_NE(output.find("locked: folder is not writable"), std::string::npos) << output;
    EXPECT_TRUE(fs::is_empty(dir / "locked"));
}

TEST(RenderCli, FullDiskFailsTheFrameAndKeepsEarlierFrames) {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a tiny tmpfs";
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    const std::string disk = dir / "disk";
    fs::create_directories(disk);
    if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=256k") != 0)
        GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
    struct Unmount {
        std::string path;
        ~Unmount() { ::umount(path.c_str()); }
    } unmount{disk};
    test::CliResult r = test::mstamp_cli("render " + scene + " --frames 1 --out " + disk);
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string first = slurp(disk + "/shot.0001.exr");
    // Fill the disk but a few hundred bytes, less than a frame.
    {
        std::ofstream filler(disk + "/filler", std::ios::binary);
        const std::string block(4096, 'x');
        while (filler.write(block.data(), block.size())) {
        }
    }
    r = test::mstamp_cli("render " + scene + " --frames 1-3 --resume --out " + disk);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("shot.0002.exr"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(disk + "/shot.0002.exr"));
    EXPECT_FALSE(fs::exists(disk + "/shot.0003.exr"));
    EXPECT_EQ(slurp(disk + "/shot.0001.exr"), first);
    for (const auto& e : fs::directory_iterator(disk)) {
        const std::string name = e.path().filename().string();
        EXPECT_TRUE(name == "shot.0001.exr" || name == "shot.0001.render.json" || name == "filler")
            << "left behind: " << name;
    }
}

}  // namespace
}  // namespace mstamp
