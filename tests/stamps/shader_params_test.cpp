// The `params` table of a motion shader: values from the scene, read-only, and which of them
// the script never reads (the unused-parameter warning of the scene commands).
#include <tbb/global_control.h>

#include <gtest/gtest.h>

#include "stamps/stamp_engine.h"
#include "tests/stamps/stamps_test_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

// Twelve clusters, ids 0..11, alive over frames 1..6 (enough to spread over threads).
core::Tracks twelve_clusters() {
    core::Tracks tracks = test::make_tracks(1, 6);
    for (int c = 0; c < 12; ++c)
        tracks.clusters.push_back(test::make_track(
            c, 1, 6, 0.1f, [=](int f) { return glm::vec3(float(c), float(f), 0); },
            [](int) { return glm::vec3(0, 24, 0); }));
    return tracks;
}

const std::vector<stamps::ShaderParam> kParams = {
    {"size", 0.25}, {"show", true}, {"brush", std::string("fish")}, {"speed", 3.0}};

struct Outcome {
    stamps::StampSet set;
    stamps::StampRunStats stats;
};

Outcome run(const std::string& text, const core::Tracks& tracks) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    stamps::ShaderLayer layer{"fish", {"p.lua", text}, &tracks, &brushes, {}, kParams};
    Outcome r;
    r.set = stamps::evaluate_stamps({layer}, &r.stats);
    return r;
}

TEST(ShaderParams, ParamsNeverReadAreReportedWhateverTheThreads) {
    // `show` is read at the top level, `brush` in every call, `size` only by the last cluster
    // on its last frame; `speed` never; `missing` is not a parameter (nil, no report).
    const std::string text =
        "local show = params['show']\n"
        "function shade(cluster, stamp)\n"
        "  stamp.brush = params.brush\n"
        "  stamp.visible = show\n"
        "  local m = params.missing\n"
        "  if cluster.id == 11 and cluster.frame == 6 then stamp.opacity = params.size end\n"
        "end\n";
    const core::Tracks tracks = twelve_clusters();
    for (int threads : {1, 2, 4}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        const Outcome r = run(text, tracks);
        ASSERT_EQ(r.stats.unread_params.size(), 1u);
        EXPECT_EQ(r.stats.unread_params[0], std::vector<std::string>{"speed"}) << threads << " threads";
        // The values reached the script: the last stamp has opacity params.size.
        ASSERT_EQ(r.set.instance_count(), 12u * 6u);
        size_t quarter = 0;
        for (const stamps::StampFrame& f : r.set.frames)
            for (const stamps::StampInstance& s : r.set.stamps_of(f)) quarter += s.opacity == 0.25f;
        EXPECT_EQ(quarter, 1u);
    }
}

TEST(ShaderParams, PairsReadsEveryParam) {
    const std::string text =
        "local n = 0\nfor k, v in pairs(params) do n = n + 1 end\n"
        "function shade(cluster, stamp)\n  stamp.brush = 'fish'\n  stamp.opacity = n / 10\nend\n";
    const Outcome r = run(text, twelve_clusters());
    ASSERT_EQ(r.stats.unread_params.size(), 1u);
    EXPECT_TRUE(r.stats.unread_params[0].empty());
    EXPECT_FLOAT_EQ(r.set.stamps.at(0).opacity, 0.4f);  // pairs saw the four params
}

TEST(ShaderParams, NothingIsReportedForALayerWithoutClusters) {
    // shade() never runs, so a param read there cannot be told from one never read.
    const Outcome r = run("function shade(cluster, stamp)\n  stamp.brush = params.brush\nend\n", test::make_tracks(1, 6));
    ASSERT_EQ(r.stats.unread_params.size(), 1u);
    EXPECT_TRUE(r.stats.unread_params[0].empty());
    EXPECT_EQ(r.set.instance_count(), 0u);
}

TEST(ShaderParams, ParamsStayReadOnly) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    const core::Tracks tracks = twelve_clusters();
    for (const char* body : {"  params.size = 2\n", "  setmetatable(params, {})\n", "  rawset(params, 'size', 2)\n"}) {
        const std::string text = "function shade(cluster, stamp)\n  stamp.brush = 'fish'\n" + std::string(body) + "end\n";
        const stamps::ShaderLayer layer{"fish", {"p.lua", text}, &tracks, &brushes, {}, kParams};
        test::expect_error([&] { stamps::evaluate_stamps({layer}); }, {"p.lua:3:", "(layer fish, cluster 0, frame 1)"});
    }
}

}  // namespace
}  // namespace mstamp
