// mstamp report: the coherence figures of a scene or of tracks/stamps files, text and JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/cluster/track_stats.h"
#include "core/io/tracks_io.h"
#include "stamps/stamp_stats.h"
#include "stamps/stamps_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

const std::string kDemo = std::string(MSTAMP_SOURCE_DIR) + "/scenes/demo/butterflies.json";

nlohmann::json parse_report(const test::CliResult& r) {
    EXPECT_EQ(r.code, 0) << r.output;
    const size_t open = r.output.find('{');
    return nlohmann::json::parse(r.output.substr(open == std::string::npos ? 0 : open));
}

TEST(ReportCli, SceneFiguresAreThoseOfItsTracksAndStamps) {
    test::ScratchDir dir;
    ASSERT_EQ(test::mstamp_cli("cluster " + kDemo + " --out " + (dir / "t.json")).code, 0);
    ASSERT_EQ(test::mstamp_cli("stamps " + kDemo + " --tracks " + (dir / "t.json") + " --out " +
                               (dir / "s.json"))
                  .code,
              0);
    const core::TrackFigures tf = core::track_figures(core::read_tracks(dir / "t.json"));
    const stamps::StampFigures sf =
        stamps::stamp_figures(stamps::read_stamps(dir / "s.json"), 1, 12).at(0);

    for (const std::string& args :
         {"report " + kDemo + " --json",
          "report --tracks " + (dir / "t.json") + " --stamps " + (dir / "s.json") + " --json"}) {
        const nlohmann::json j = parse_report(test::mstamp_cli(args));
        EXPECT_EQ(j["format"], "mstamp.report/1") << args;
        EXPECT_EQ(j["frames"], nlohmann::json::array({1, 12}));
        ASSERT_EQ(j["layers"].size(), 1u) << args;
        const nlohmann::json& l = j["layers"][0];
        EXPECT_EQ(l["name"], "butterflies") << args;  // from the stamps' only layer in file mode
        EXPECT_EQ(l["clusters"], tf.clusters);
        EXPECT_EQ(l["cluster_life_median"], tf.life_median);
        EXPECT_EQ(l["one_frame_clusters"], tf.one_frame);
        EXPECT_EQ(l["births"], tf.births);
        EXPECT_EQ(l["births_per_live_cluster_frame"], tf.births_per_live_cluster_frame);
        EXPECT_EQ(l["splits"], tf.splits);
        EXPECT_EQ(l["merges"], tf.merges);
        EXPECT_EQ(l["stamps"], sf.stamps);
        EXPECT_EQ(l["stamp_life_median"], sf.life_median);
        EXPECT_EQ(l["pops"], sf.popped());
        EXPECT_EQ(l["pops"], 0) << "the shipped butterfly shader brings its stamps in and out";
        EXPECT_TRUE(l["clips"].contains("spawn")) << l.dump();
    }
    // Text: one block per layer.
    const test::CliResult text = test::mstamp_cli("report " + kDemo);
    EXPECT_EQ(text.code, 0) << text.output;
    EXPECT_NE(text.output.find("layer butterflies (frames 1-12)"), std::string::npos)
        << text.output;
    EXPECT_NE(text.output.find(std::to_string(tf.clusters) + "; life median"), std::string::npos)
        << text.output;
    EXPECT_NE(text.output.find("0 pops (0 in, 0 out)"), std::string::npos) << text.output;
}

TEST(ReportCli, BadUseExitsTwoNamingThePlace) {
    test::ScratchDir dir;
    struct Case {
        std::string args, message;
    };
    for (const Case& c : std::vector<Case>{
             {"report", "give a SCENE, or --tracks and/or --stamps files"},
             {"report --stamps " + (dir / "none.json") + " --layer fish",
              "--layer names the layer of --tracks"},
             {"report --tracks " + (dir / "none.json"), (dir / "none.json")},
             {"report " + kDemo + " --bogus 1", "unknown option --bogus"},
         }) {
        const test::CliResult r = test::mstamp_cli(c.args);
        EXPECT_EQ(r.code, 2) << c.args << ": " << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    }
}

}  // namespace
}  // namespace mstamp
