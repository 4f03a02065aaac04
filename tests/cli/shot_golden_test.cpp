// Golden shot tests: every shipped shot (scenes/shots) run end to end at a tiny size — its
// simulation scaled down, a few frames at 96×54 — with the tracks and stamps compared exactly
// with stored JSON and the frames compared through `mstamp diff` under a FLIP threshold.
//
// Regenerate the goldens (after a deliberate change, and look at them):
//   MSTAMP_UPDATE_GOLDEN=1 build/tests/cli_tests --gtest_filter='Shots/ShotGolden.*'
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

namespace fs = std::filesystem;

/// One shot and how to make it tiny: simulation scale, frames, and overrides that keep
/// clusters at that scale (fewer particles per cluster).
struct ShotCase {
    const char* name;
    std::vector<std::string> layers;  ///< layer names (the tracks files of a multi-layer scene)
    double scale;
    int end;
    std::vector<int> frames;
    std::vector<std::string> overrides;
};

const std::vector<ShotCase>& shots() {
    static const std::vector<ShotCase> all = {
        {"butterfly_wave", {"butterflies"}, 0.3, 30, {6, 24}, {"/layers/0/cluster/min_points=5"}},
        {"butterfly_drape", {"butterflies"}, 0.3, 40, {12, 36}, {"/layers/0/cluster/min_points=3"}},
        {"fish_bump", {"fish"}, 0.4, 20, {8, 18}, {"/render/base/radius=0.07", "/render/base/voxel_size=0.04"}},
        {"birds_bump", {"birds"}, 0.4, 20, {8, 18}, {"/render/base/radius=0.07", "/render/base/voxel_size=0.04"}},
        {"collide", {"fish", "birds"}, 0.4, 32, {14, 30},
         {"/layers/1/cluster/min_points=3", "/render/base/radius=0.07", "/render/base/voxel_size=0.04"}},
        {"springs", {"springs"}, 0.3, 20, {6, 18}, {"/layers/0/cluster/min_points=5"}},
    };
    return all;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string frame_name(const std::string& shot, int frame) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04d", frame);
    return shot + "." + buf + ".exr";
}

class ShotGolden : public ::testing::TestWithParam<ShotCase> {};

TEST_P(ShotGolden, TracksStampsAndFramesMatchTheGoldens) {
    const ShotCase& shot = GetParam();
    test::ScratchDir dir;
    const std::string scene = std::string(MSTAMP_SOURCE_DIR) + "/scenes/shots/" + shot.name + ".json";
    const fs::path golden = fs::path(MSTAMP_SOURCE_DIR) / "tests/golden/shots" / shot.name;
    const bool update = std::getenv("MSTAMP_UPDATE_GOLDEN") != nullptr;

    std::string set = " --set /input/simulate/scale=" + std::to_string(shot.scale) + " --set /input/simulate/cache=" +
                      (dir / "cache") + " --set /frames/end=" + std::to_string(shot.end) +
                      " --set '/render/aovs=[\"stamp_id\"]'";
    for (const std::string& o : shot.overrides) set += " --set '" + o + "'";

    test::CliResult r = test::mstamp_cli("cluster " + scene + set + " --out " + (dir / "tracks.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("stamps " + scene + set + " --tracks " + (dir / "tracks.json") + " --out " +
                         (dir / "stamps.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("render " + scene + set + " --stamps " + (dir / "stamps.json") + " --resolution 96x54 --spp 4" +
                         " --frames " + std::to_string(shot.frames.front()) + "-" + std::to_string(shot.frames.back()) +
                         " --out " + (dir / "frames"));
    ASSERT_EQ(r.code, 0) << r.output;

    std::vector<std::string> json = {"stamps.json"};
    for (const std::string& layer : shot.layers)
        json.push_back(shot.layers.size() == 1 ? "tracks.json" : "tracks." + layer + ".json");
    if (update) {
        fs::create_directories(golden);
        for (const std::string& f : json) fs::copy_file(dir / f, golden / f, fs::copy_options::overwrite_existing);
        for (int frame : shot.frames)
            fs::copy_file(dir / ("frames/" + frame_name(shot.name, frame)), golden / frame_name(shot.name, frame),
                          fs::copy_options::overwrite_existing);
        GTEST_SKIP() << "goldens of " << shot.name << " written to " << golden;
    }

    for (const std::string& f : json) {
        ASSERT_TRUE(fs::exists(golden / f)) << (golden / f) << " is missing; see the top of this file";
        EXPECT_TRUE(slurp(dir / f) == slurp((golden / f).string())) << f << " differs from " << (golden / f);
    }
    // The shot does something: stamps on the golden frames.
    EXPECT_NE(slurp(dir / "stamps.json").find("\"brush\": \""), std::string::npos);
    for (int frame : shot.frames) {
        const std::string name = frame_name(shot.name, frame);
        r = test::mstamp_cli("diff " + (golden / name).string() + " " + (dir / ("frames/" + name)) +
                             " --metric flip --max 0.02");
        EXPECT_EQ(r.code, 0) << name << ": " << r.output;
    }
}

INSTANTIATE_TEST_SUITE_P(Shots, ShotGolden, ::testing::ValuesIn(shots()),
                         [](const ::testing::TestParamInfo<ShotCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace mstamp
