// mstamp render and mstamp prepare: frames, AOVs, --resume, determinism, and the write faults.
#include <sys/mount.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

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
    EXPECT_NE(r.output.find("frame 3: stamp"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("brush 'moth' is not a brush of layer 'butterflies' (its brushes: butterfly)"),
              std::string::npos)
        << r.output;
    EXPECT_TRUE(fs::exists(dir / "frames/shot.0002.exr"));  // frames before it were written
    EXPECT_FALSE(fs::exists(dir / "frames/shot.0003.exr"));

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
    EXPECT_NE(r.output.find(scene + ":/render/samples: must be >= 1"), std::string::npos) << r.output;

    r = test::mstamp_cli("render " + kSource + "/scenes/demo/butterflies.json");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("no 'render' section"), std::string::npos) << r.output;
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
