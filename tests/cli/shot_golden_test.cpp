// Golden shot tests: every shipped shot (scenes/shots) run end to end at a tiny size — its
// simulation scaled down, a few frames at 96×54 — with the tracks and stamps compared exactly
// with stored JSON and the frames compared channel by channel (tests/golden_compare.h): beauty by
// RMSE on the unclamped values and by FLIP, every id and Cryptomatte channel exactly, albedo / N /
// Z within a tight tolerance, under thresholds measured from the seed-to-seed noise
// (tests/golden/README.md; `Shots/ShotGolden.DISABLED_SeedToSeedNoise/*` prints it).
//
// Regenerate the goldens (after a deliberate change, and look at them):
//   MSTAMP_UPDATE_GOLDEN=1 build/tests/cli_tests --gtest_filter='Shots/ShotGolden.*'
// Only the value 1 updates. The checks that need no golden still run first, the old-vs-new
// figures are printed, and every test is reported as skipped, never passed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/tracks_io.h"
#include "render/image_io.h"
#include "stamps/stamps_io.h"
#include "tests/cli_util.h"
#include "tests/golden_compare.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

namespace fs = std::filesystem;

/// What one layer of a shot must show at the golden scale, whatever the exact bytes: figures of
/// `mstamp report` (cluster life, events, clips that play) with margins below the measured ones.
struct LayerExpect {
    const char* layer;
    double min_life_median;  ///< frames
    size_t min_splits, min_merges;
    std::vector<std::string> clips;  ///< clips that must play
};

/// One shot and how to make it tiny: simulation scale, frames, and overrides that keep
/// clusters at that scale (fewer particles per cluster), and the behaviour it must show there.
struct ShotCase {
    const char* name;
    std::vector<std::string> layers;  ///< layer names (the tracks files of a multi-layer scene)
    double scale;
    int end;
    std::vector<int> frames;
    std::vector<std::string> overrides;
    std::vector<LayerExpect> expect;
};

const std::vector<ShotCase>& shots() {
    static const std::vector<ShotCase> all = {
        // Butterflies land, idle on calm cloth for about a second and take off (median life 26
        // measured at this scale).
        {"butterfly_wave",
         {"butterflies"},
         0.3,
         60,
         {30, 54},
         {},
         {{"butterflies", 18, 0, 0, {"spawn", "idle", "takeoff"}}}},
        {"butterfly_drape",
         {"butterflies"},
         0.3,
         60,
         {20, 56},
         {"/layers/0/cluster/min_points=3"},
         {{"butterflies", 10, 0, 0, {"spawn", "idle", "takeoff"}}}},
        {"fish_bump",
         {"fish"},
         0.4,
         30,
         {10, 26},
         {"/layers/0/cluster/min_points=10", "/render/base/radius=0.07",
          "/render/base/voxel_size=0.04"},
         {{"fish", 12, 1, 1, {"swim"}}}},
        {"birds_bump",
         {"birds"},
         0.4,
         30,
         {10, 26},
         {"/layers/0/cluster/min_points=10", "/render/base/radius=0.07",
          "/render/base/voxel_size=0.04"},
         {{"birds", 12, 1, 1, {"flap", "glide"}}}},
        {"collide",
         {"fish", "birds"},
         0.4,
         40,
         {16, 34},
         {"/layers/0/cluster/min_points=8", "/layers/1/cluster/min_points=3",
          "/render/base/radius=0.07", "/render/base/voxel_size=0.04"},
         {{"fish", 10, 10, 5, {"swim"}}, {"birds", 10, 1, 1, {"flap", "glide"}}}},
        {"springs",
         {"springs"},
         0.3,
         30,
         {8, 24},
         {"/layers/0/cluster/min_points=5"},
         {{"springs", 20, 0, 0, {""}}}},
        // Butterflies land on the dancer's shirt, idle and take off when the turn or a raised
        // arm speeds it up (median life 25.5 measured at this scale over these 72 frames; the
        // coarser shirt swings more than the shipped one, whose median is 78 over 120).
        {"butterfly_shirt",
         {"butterflies"},
         0.5,
         72,
         {30, 66},
         {"/layers/0/cluster/min_points=4"},
         {{"butterflies", 18, 0, 0, {"spawn", "idle", "takeoff"}}}},
        // Fish on the water the hand lifts, until it is poured back (median life 45.5 measured
        // at this scale; the frames show the lifted handful and the pour).
        {"hand_pond",
         {"fish"},
         0.4,
         100,
         {60, 98},
         {"/layers/0/cluster/min_points=4", "/render/base/radius=0.09",
          "/render/base/voxel_size=0.045"},
         {{"fish", 40, 0, 0, {"swim"}}}},
    };
    return all;
}

/// The behaviour checks: every layer's figures from `mstamp report` on the run's own tracks
/// and stamps. No stamp may pop; lives, events and clips at least as the case expects.
void expect_behaviour(const ShotCase& shot, const std::string& report_json) {
    const nlohmann::json report = nlohmann::json::parse(report_json.substr(report_json.find('{')));
    for (const LayerExpect& e : shot.expect) {
        const nlohmann::json* layer = nullptr;
        for (const nlohmann::json& l : report["layers"])
            if (l["name"] == e.layer) layer = &l;
        ASSERT_NE(layer, nullptr) << shot.name << ": no layer " << e.layer << " in the report";
        const nlohmann::json& l = *layer;
        const std::string what = std::string(shot.name) + "/" + e.layer + ": " + l.dump();
        EXPECT_EQ(l["pops"], 0) << what;
        EXPECT_GE(l["cluster_life_median"].get<double>(), e.min_life_median) << what;
        EXPECT_LE(l["one_frame_clusters"].get<double>(), 0.1 * l["clusters"].get<double>()) << what;
        EXPECT_GE(l["splits"].get<size_t>(), e.min_splits) << what;
        EXPECT_GE(l["merges"].get<size_t>(), e.min_merges) << what;
        for (const std::string& clip : e.clips)
            EXPECT_TRUE(l["clips"].contains(clip.empty() ? "(rest)" : clip))
                << "clip '" << clip << "' never plays: " << what;
    }
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// Measured with ShotGolden.DISABLED_SeedToSeedNoise (tests/golden/README.md): re-seeding a
// 4 spp shot frame gives a beauty relative RMSE of at least 0.077 (butterfly_shirt; up to 7.3,
// hand_pond, whose water sends fireflies) and a mean FLIP of at least 0.036 (butterfly_shirt; up
// to 0.10, hand_pond). The thresholds are a tenth of the smallest, rounded down.
test::GoldenTolerances frame_tolerances() {
    test::GoldenTolerances t;
    t.beauty_relative_rmse = 0.007;
    t.beauty_flip = 0.003;
    return t;
}

// Every AOV a frame can hold, so that every one is compared with the goldens.
const char* const kAllAovs =
    "'/render/"
    "aovs=[\"albedo\",\"N\",\"Z\",\"stamp_id\",\"cluster_id\",\"brush\",\"crypto_stamp\",\"crypto_"
    "brush\"]'";

/// What an update prints for a JSON golden: its counts before and after, and whether the bytes
/// changed.
std::string json_figures(const std::string& name, const std::string& old_text,
                         const std::string& new_text) {
    auto counts = [&](const std::string& text) -> std::string {
        if (text.empty()) return "none";
        if (name.rfind("stamps", 0) == 0) {
            const stamps::StampSet set = stamps::parse_stamps(text, name);
            return std::to_string(set.frames.size()) + " frames, " +
                   std::to_string(set.instance_count()) + " stamps";
        }
        const core::Tracks tracks = core::parse_tracks(text, name);
        size_t samples = 0;
        for (const core::ClusterTrack& t : tracks.clusters) samples += t.samples.size();
        return std::to_string(tracks.clusters.size()) + " clusters, " + std::to_string(samples) +
               " samples";
    };
    return name + ": old " + counts(old_text) + "; new " + counts(new_text) +
           (old_text == new_text ? " (same bytes)" : " (bytes differ)");
}

std::string frame_name(const std::string& shot, int frame) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04d", frame);
    return shot + "." + buf + ".exr";
}

/// The --set options that make `shot` tiny, its simulation cached in `dir`, every AOV on.
std::string shot_overrides(const ShotCase& shot, const test::ScratchDir& dir) {
    std::string set = " --set /input/simulate/scale=" + std::to_string(shot.scale) +
                      " --set /input/simulate/cache=" + (dir / "cache") +
                      " --set /frames/end=" + std::to_string(shot.end) + " --set " + kAllAovs;
    for (const std::string& o : shot.overrides) set += " --set '" + o + "'";
    return set;
}

class ShotGolden : public ::testing::TestWithParam<ShotCase> {};

TEST_P(ShotGolden, TracksStampsAndFramesMatchTheGoldens) {
    const ShotCase& shot = GetParam();
    test::ScratchDir dir;
    const std::string scene = std::string(MSTAMP_SOURCE_DIR) + "/scenes/shots/" + shot.name + ".json";
    const fs::path golden = fs::path(MSTAMP_SOURCE_DIR) / "tests/golden/shots" / shot.name;
    const bool update = test::is_golden_update_mode();

    const std::string set = shot_overrides(shot, dir);

    test::CliResult r = test::mstamp_cli("cluster " + scene + set + " --out " + (dir / "tracks.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("stamps " + scene + set + " --tracks " + (dir / "tracks.json") + " --out " +
                         (dir / "stamps.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("render " + scene + set + " --stamps " + (dir / "stamps.json") + " --resolution 96x54 --spp 4" +
                         " --frames " + std::to_string(shot.frames.front()) + "-" + std::to_string(shot.frames.back()) +
                         " --out " + (dir / "frames"));
    ASSERT_EQ(r.code, 0) << r.output;

    // The behaviour, from the run's own tracks and stamps (before any byte comparison).
    r = test::mstamp_cli("report " + scene + set + " --tracks " + (dir / "tracks.json") +
                         " --stamps " + (dir / "stamps.json") + " --json");
    ASSERT_EQ(r.code, 0) << r.output;
    expect_behaviour(shot, r.output);

    std::vector<std::string> json = {"stamps.json"};
    for (const std::string& layer : shot.layers)
        json.push_back(shot.layers.size() == 1 ? "tracks.json" : "tracks." + layer + ".json");

    // Checks that need no golden; they run in update mode too, before anything is rewritten.
    for (const std::string& f : json) ASSERT_TRUE(fs::exists(dir / f)) << f << " was not written";
    // The shot does something: stamps on the golden frames.
    EXPECT_NE(slurp(dir / "stamps.json").find("\"brush\": \""), std::string::npos);

    if (update) {
        if (::testing::Test::HasFailure())
            FAIL() << shot.name << ": the checks above failed; goldens not rewritten";
        fs::create_directories(golden);
        for (const std::string& f : json) {
            const std::string old_text = fs::exists(golden / f) ? slurp((golden / f).string()) : "";
            std::printf("%s %s\n", shot.name, json_figures(f, old_text, slurp(dir / f)).c_str());
            fs::copy_file(dir / f, golden / f, fs::copy_options::overwrite_existing);
        }
        for (int frame : shot.frames) {
            const std::string name = frame_name(shot.name, frame);
            const std::string figures =
                fs::exists(golden / name)
                    ? test::compare_golden_images(render::read_image((golden / name).string()),
                                                  render::read_image(dir / ("frames/" + name)),
                                                  frame_tolerances())
                          .figures
                    : "(no old golden)";
            std::printf("%s old vs new: %s\n", name.c_str(), figures.c_str());
            fs::copy_file(dir / ("frames/" + name), golden / name,
                          fs::copy_options::overwrite_existing);
        }
        GTEST_SKIP() << "rewrote the goldens of " << shot.name << " in " << golden
                     << " (update mode: not a pass; commit them on their own with the figures)";
    }

    for (const std::string& f : json) {
        ASSERT_TRUE(fs::exists(golden / f)) << (golden / f) << " is missing; see the top of this file";
        EXPECT_TRUE(slurp(dir / f) == slurp((golden / f).string())) << f << " differs from " << (golden / f);
    }
    for (int frame : shot.frames) {
        const std::string name = frame_name(shot.name, frame);
        ASSERT_TRUE(fs::exists(golden / name))
            << (golden / name) << " is missing; see the top of this file";
        const test::GoldenReport report = test::compare_golden_images(
            render::read_image((golden / name).string()),
            render::read_image(dir / ("frames/" + name)), frame_tolerances());
        std::string why;
        for (const std::string& f : report.failures) why += "\n  " + f;
        EXPECT_TRUE(report.passed())
            << name << " differs from its golden:" << why << "\n  (" << report.figures << ")";
    }
}

// Prints what re-seeding the render (seeds 2-5 against seed 1) does to each golden frame, the
// measurement behind frame_tolerances() (tests/golden/README.md). Run with
//   build/tests/cli_tests --gtest_filter='Shots/ShotGolden.DISABLED_SeedToSeedNoise/*'
//   --gtest_also_run_disabled_tests
TEST_P(ShotGolden, DISABLED_SeedToSeedNoise) {
    const ShotCase& shot = GetParam();
    test::ScratchDir dir;
    const std::string scene =
        std::string(MSTAMP_SOURCE_DIR) + "/scenes/shots/" + shot.name + ".json";
    const std::string set = shot_overrides(shot, dir);
    test::CliResult r =
        test::mstamp_cli("cluster " + scene + set + " --out " + (dir / "tracks.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = test::mstamp_cli("stamps " + scene + set + " --tracks " + (dir / "tracks.json") +
                         " --out " + (dir / "stamps.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (int seed = 1; seed <= 5; ++seed) {
        r = test::mstamp_cli(
            "render " + scene + set + " --set /render/seed=" + std::to_string(seed) + " --stamps " +
            (dir / "stamps.json") + " --resolution 96x54 --spp 4 --frames " +
            std::to_string(shot.frames.front()) + "-" + std::to_string(shot.frames.back()) +
            " --out " + (dir / ("frames" + std::to_string(seed))));
        ASSERT_EQ(r.code, 0) << r.output;
    }
    test::GoldenTolerances report_only;
    report_only.beauty_relative_rmse = report_only.beauty_flip = 1e30;
    for (int frame : shot.frames)
        for (int seed = 2; seed <= 5; ++seed) {
            const std::string name = frame_name(shot.name, frame);
            const test::GoldenReport report = test::compare_golden_images(
                render::read_image(dir / ("frames1/" + name)),
                render::read_image(dir / ("frames" + std::to_string(seed) + "/" + name)),
                report_only);
            std::printf("%s seed 1 vs %d: %s\n", name.c_str(), seed, report.figures.c_str());
        }
}

INSTANTIATE_TEST_SUITE_P(Shots, ShotGolden, ::testing::ValuesIn(shots()),
                         [](const ::testing::TestParamInfo<ShotCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace mstamp
