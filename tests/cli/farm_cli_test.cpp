// mstamp farm without a cluster: stand-in sbatch/squeue scripts on PATH record what would be
// submitted, so submission, resubmission of missing frames, status and finish are checked here;
// tests/farm/slurm_farm_test.sh runs the same through a real Slurm.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "render/image_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A scene of frames 1-6 whose output pattern is out/wave.####.exr.
std::string write_scene(const test::ScratchDir& dir) {
    const std::string src = MSTAMP_SOURCE_DIR;
    const std::string path = dir / "shot.json";
    test::write_text(path,
                     R"({"format": "mstamp.scene/1", "frames": {"start": 1, "end": 6, "fps": 24},
      "input": {"type": "mesh", "path": ")" +
                         src + R"(/scenes/demo/wave.####.ply"},
      "layers": [{"name": "butterflies", "select": {"feature": "P.y", "gt": 0.06},
        "cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3.0, "velocity": "cluster"},
        "brushes": {"butterfly": {"path": ")" +
                         src + R"(/scenes/brushes/butterfly.glb"}},
        "shader": {"path": ")" +
                         src + R"(/scenes/shaders/butterfly.lua"}}],
      "render": {"resolution": [64, 36], "samples": 4,
        "camera": {"position": [0.5, 1.2, 2.2], "look_at": [0.5, 0, 0.5], "fov": 45},
        "lights": [{"type": "sun", "direction": [-1, -2, -1], "intensity": 3}],
        "output": "out/wave.####.exr"}})");
    return path;
}

/// A flat 8×4 RGBA EXR standing in for a rendered frame.
void write_frame(const std::string& path, float level) {
    render::Image image;
    image.width = 8;
    image.height = 4;
    image.channels = {"R", "G", "B", "A"};
    for (int i = 0; i < 32; ++i)
        image.pixels.insert(image.pixels.end(), {level, level, level, 1.0f});
    render::write_exr(path, image);
}

void write_tool(const std::string& path, const std::string& body) {
    test::write_text(path, "#!/bin/sh\n" + body);
    ::chmod(path.c_str(), 0755);
}

/// Stand-in sbatch (logs its arguments, prints ids 101, 102, ...) and squeue (prints what the
/// file `queue` says) in a folder put first on PATH for the test's lifetime.
class FakeSlurm {
  public:
    explicit FakeSlurm(const test::ScratchDir& dir)
        : m_bin(dir / "bin"), m_old_path(std::getenv("PATH")) {
        fs::create_directories(m_bin);
        write_tool(m_bin + "/sbatch",
                   "n=$(cat " + m_bin + "/next 2>/dev/null || echo 101)\necho $((n + 1)) > " +
                       m_bin + "/next\necho \"$@\" >> " + m_bin + "/sbatch.log\necho \"$n\"\n");
        write_tool(m_bin + "/squeue", "cat " + m_bin + "/queue 2>/dev/null\n");
        write_tool(m_bin + "/sacct", "exit 1\n");
        ::setenv("PATH", (m_bin + ":" + m_old_path).c_str(), 1);
    }
    ~FakeSlurm() { ::setenv("PATH", m_old_path.c_str(), 1); }
    std::string log() const { return slurp(m_bin + "/sbatch.log"); }
    void set_queue(const std::string& text) const { test::write_text(m_bin + "/queue", text); }

  private:
    std::string m_bin;
    std::string m_old_path;
};

TEST(FarmCli, DryRunPrintsTheScriptsAndWritesNothing) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    const test::CliResult r =
        test::mstamp_cli("farm submit " + scene + " --chunk 4 --spp 8 --partition gpu --dry-run");
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string out = fs::weakly_canonical(dir.path()).string() + "/out";
    EXPECT_NE(r.output.find("6 to render (1-6) in 2 task(s)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("#SBATCH --array=1-2"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("#SBATCH --partition=gpu"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("1) frames=1-4 ;;"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("2) frames=5-6 ;;"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("prepare '" + fs::weakly_canonical(scene).string() + "' --out '" + out +
                            "/farm/cache'"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("--from '" + out + "/farm/cache' --frames \"$frames\" --out '" + out +
                            "' --resume --spp 8"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("farm finish '" + out + "'"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(FarmCli, SubmitRecordsJobsAndResubmitsOnlyMissingFrames) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    FakeSlurm slurm(dir);
    const std::string out = dir / "renders";
    test::CliResult r = test::mstamp_cli("farm submit " + scene + " --chunk 2 --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("prepare job 101"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("render  job 102 (array 1-3)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("finish  job 103"), std::string::npos) << r.output;
    const std::string farm = out + "/farm";
    EXPECT_EQ(
        slurm.log(),
        "--parsable " + farm +
            "/scripts/1/prepare.sh\n--parsable --kill-on-invalid-dep=yes "
            "--dependency=afterok:101 " +
            farm +
            "/scripts/1/render.sh\n--parsable --kill-on-invalid-dep=yes --dependency=afterok:102 " +
            farm + "/scripts/1/finish.sh\n");
    const std::string record = slurp(farm + "/submission.json");
    EXPECT_NE(record.find("\"mstamp\": \"" + std::string(MSTAMP_BINARY)), std::string::npos)
        << record;
    EXPECT_NE(record.find("\"render_job\": \"102\""), std::string::npos) << record;
    EXPECT_TRUE(fs::is_directory(farm + "/logs"));

    // While the array is queued, a second submission is refused.
    slurm.set_queue("102_[1-3]|PENDING|Dependency\n");
    r = test::mstamp_cli("farm submit " + scene + " --chunk 2 --out " + out);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("submission 1 still has jobs queued or running (102_1 PENDING"),
              std::string::npos)
        << r.output;

    // Task 2 ran, task 3 failed after writing frame 5; frames 1, 2 and 5 exist, 3, 4 and 6 do not.
    slurm.set_queue(
        "101|COMPLETED|None\n102_1|COMPLETED|None\n102_2|RUNNING|None\n102_3|FAILED|"
        "NonZeroExitCode\n");
    for (int f : {1, 2, 5}) write_frame(out + "/wave.000" + std::to_string(f) + ".exr", 0.5f);
    test::write_text(farm + "/logs/render-102_3.log",
                     "mstamp farm: task 3 renders frames 5-6 on node1\nshot.json: brush butterfly: "
                     "no such file\n");
    r = test::mstamp_cli("farm status " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("frames: 3 of 6 done, 2 running, 0 pending, 1 failed"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("render 102_3 frames 5-6: FAILED (NonZeroExitCode)"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("error: render 102_3: shot.json: brush butterfly: no such file"),
              std::string::npos)
        << r.output;

    // A truncated frame 2 counts as missing; the resubmission covers 2-4 and 6 in chunks of 2.
    test::write_text(out + "/wave.0002.exr", "truncated");
    slurm.set_queue("");
    r = test::mstamp_cli("farm submit " + scene + " --chunk 2 --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("submission 2 of"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("4 to render (2-4, 6) in 3 task(s)"), std::string::npos) << r.output;
    const std::string script = slurp(farm + "/scripts/2/render.sh");
    EXPECT_NE(script.find("1) frames=2-3 ;;\n    2) frames=4-4 ;;\n    3) frames=6-6 ;;"),
              std::string::npos)
        << script;
    EXPECT_NE(slurp(farm + "/submission.json").find("\"number\": 2"), std::string::npos);

    // finish fails naming the missing frames, then writes the contact sheet once all are there.
    r = test::mstamp_cli("farm finish " + out);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("4 of 6 frames missing or incomplete"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(": 2-4, 6"), std::string::npos) << r.output;
    for (int f : {2, 3, 4, 6}) write_frame(out + "/wave.000" + std::to_string(f) + ".exr", 0.25f);
    r = test::mstamp_cli("farm finish " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    const render::Image sheet = render::read_image(out + "/wave.contact.png");
    EXPECT_GT(sheet.width, 8);
    r = test::mstamp_cli("farm submit " + scene + " --chunk 2 --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("all 6 frames 1-6 are complete; nothing to submit"), std::string::npos)
        << r.output;
}

TEST(FarmCli, BadInputIsExitCodeTwo) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    test::CliResult r = test::mstamp_cli("farm submit " + scene + " --dry-run");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("--chunk N"), std::string::npos) << r.output;
    r = test::mstamp_cli("farm submit " + scene + " --chunk 2 --frames 4-9 --dry-run");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("outside the scene's 1-6"), std::string::npos) << r.output;
    r = test::mstamp_cli("farm submit " + scene + " --chunk 2 --resolution 64by36 --dry-run");
    EXPECT_EQ(r.code, 2);
    r = test::mstamp_cli("farm submit " + std::string(MSTAMP_SOURCE_DIR) +
                         "/scenes/demo/butterflies.json --chunk 2");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("butterflies.json:/render: a farm render needs"), std::string::npos)
        << r.output;
    r = test::mstamp_cli("farm status " + (dir / "nothing"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("nothing/farm/submission.json: no farm submission here"),
              std::string::npos)
        << r.output;
    r = test::mstamp_cli("farm launch " + scene);
    EXPECT_EQ(r.code, 2);

    // No sbatch on PATH: a clear message, nothing written.
    const std::string old_path = std::getenv("PATH");
    ::setenv("PATH", (dir / "empty-bin").c_str(), 1);
    r = test::mstamp_cli("farm submit " + scene + " --chunk 2");
    ::setenv("PATH", old_path.c_str(), 1);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("sbatch not found on PATH"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace mstamp
