// mstamp.tracks/1 round trips and located errors.
#include "core/io/tracks_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include <tbb/global_control.h>

#include "core/atomic_file.h"

#include "tests/test_util.h"

namespace mstamp {
namespace {

core::Tracks sample_tracks() {
    core::Tracks t;
    t.fps = 24;
    t.first_frame = 1;
    t.last_frame = 3;
    t.params.radius = 0.1;
    t.params.tolerance = 0.3;
    t.params.max_velocity = 3.0;
    t.params.velocity = core::VelocityMode::Cluster;
    t.params.min_points = 4;
    t.feature_names = {"curvature", "speed"};
    for (int id = 0; id < 2; ++id) {
        core::ClusterTrack c;
        c.id = id;
        c.birth = 1 + id;
        c.death = 3;
        if (id == 1) c.split_from = 0;
        for (int f = c.birth; f <= c.death; ++f) {
            core::ClusterSample s;
            s.frame = f;
            s.center = {0.1f * float(f), -2.5f, 1e-7f};
            s.radius = 0.09f;
            s.velocity = s.point_velocity = {1.0f / 3.0f, 0, 0};
            s.cluster_velocity = {0, 0.25f, 0};
            s.normal = {0, 1, 0};
            s.count = 412 + f;
            s.trajectory_curvature = 1.5f;
            s.features = {1.2f, float(f)};
            c.samples.push_back(s);
        }
        t.clusters.push_back(c);
    }
    return t;
}

TEST(TracksIo, RoundTripIsExact) {
    const core::Tracks t = sample_tracks();
    const std::string text = core::encode_tracks(t);
    EXPECT_EQ(text.rfind("{\"format\": \"mstamp.tracks/1\", \"fps\": 24, \"frames\": [1, 3],", 0),
              0u)
        << text;
    EXPECT_NE(
        text.find(
            "\"params\": {\"radius\": 0.1, \"tolerance\": 0.3, \"max_velocity\": 3, \"velocity\": "
            "\"cluster\", \"min_points\": 4}"),
        std::string::npos)
        << text;
    EXPECT_NE(text.find("\"split_from\": null, \"merge_into\": null"), std::string::npos);
    EXPECT_NE(text.find("\"features\": {\"curvature\": 1.2, \"speed\": 2}"), std::string::npos);
    const core::Tracks back = core::parse_tracks(text, "t.json");
    EXPECT_EQ(core::encode_tracks(back), text);
    ASSERT_EQ(back.clusters.size(), 2u);
    EXPECT_EQ(back.feature_names, t.feature_names);
    EXPECT_EQ(*back.clusters[1].split_from, 0);
    EXPECT_EQ(back.clusters[1].samples[0].center, t.clusters[1].samples[0].center);
    EXPECT_EQ(back.clusters[0].samples[2].velocity.x, 1.0f / 3.0f);
    EXPECT_EQ(back.params.velocity, core::VelocityMode::Cluster);

    test::ScratchDir dir;
    core::write_tracks(dir / "tracks.json", t);
    EXPECT_EQ(core::encode_tracks(core::read_tracks(dir / "tracks.json")), text);
}

TEST(TracksIo, EmptyTracks) {
    core::Tracks t;
    const std::string text = core::encode_tracks(t);
    EXPECT_EQ(core::encode_tracks(core::parse_tracks(text, "e.json")), text);
}

void expect_bad(const std::string& from, const std::string& to,
                std::initializer_list<std::string> fragments) {
    std::string text = core::encode_tracks(sample_tracks());
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    test::expect_error([&] { core::parse_tracks(text, "t.json"); }, fragments);
}

TEST(TracksIo, ErrorsNameTheFileAndPointer) {
    expect_bad("mstamp.tracks/1", "mstamp.tracks/9",
               {"t.json:/format: expected \"mstamp.tracks/1\""});
    expect_bad("\"radius\": 0.1", "\"radius\": -1",
               {"t.json:/params", "radius must be > 0, got -1"});
    expect_bad("\"velocity\": \"cluster\"", "\"velocity\": \"fast\"",
               {"t.json:/params/velocity", "\"fast\""});
    expect_bad("\"radius\": 0.09", "\"radius\": -0.09",
               {"t.json:/clusters/0/samples/0/radius: must be >= 0"});
    expect_bad("\"center\": [0.1, -2.5, 1e-07]", "\"center\": [0.1, -2.5]",
               {"t.json:/clusters/0/samples/0/center: expected an array of 3 numbers"});
    expect_bad("\"split_from\": 0", "\"split_from\": 7",
               {"t.json:/clusters/1/split_from: no cluster has id 7"});
    expect_bad("\"death\": 3, \"split_from\": null", "\"death\": 2, \"split_from\": null",
               {"t.json:/clusters/0/samples: expected 2 samples"});
    expect_bad("\"count\": 413,", "\"count\": 413, \"colour\": 1,",
               {"t.json:/clusters/0/samples/0/colour: unknown key"});
    expect_bad("{\"frame\": 2, \"center\": [0.2", "{\"frame\": 5, \"center\": [0.2",
               {"t.json:/clusters/0/samples/1/frame: expected frame 2, got 5"});
    expect_bad("\"features\": {\"curvature\": 1.2, \"speed\": 2}",
               "\"features\": {\"speed\": 2, \"curvature\": 1.2}",
               {"t.json:/clusters/0/samples/1/features/speed", "expected feature \"curvature\""});
    expect_bad("\"id\": 1", "\"id\": 0", {"t.json:/clusters/1/id: ids must increase"});
    expect_bad("\"fps\": 24,", "", {"t.json:/: missing key \"fps\""});
    test::expect_error([] { core::parse_tracks("{\"format\": ", "broken.json"); },
                       {"broken.json: invalid JSON"});
    expect_bad("\"fps\": 24", "\"fps\": 1e400", {"t.json: invalid JSON", "1e400"});
    test::expect_error([] { core::read_tracks("/nonexistent/tracks.json"); },
                       {"/nonexistent/tracks.json"});
}

TEST(TracksIo, EveryValueIsCheckedForTypeAndRange) {
    // Numbers too large for the floats they are read into are not finite.
    expect_bad("\"center\": [0.1, -2.5, 1e-07]", "\"center\": [0.1, 1e39, 1e-07]",
               {"t.json:/clusters/0/samples/0/center/1: must be finite"});
    expect_bad("\"velocity\": [0.33333334, 0, 0]", "\"velocity\": [0.33333334, 0, -1e300]",
               {"t.json:/clusters/0/samples/0/velocity/2: must be finite"});
    expect_bad("\"normal\": [0, 1, 0]", "\"normal\": [0, \"up\", 0]",
               {"t.json:/clusters/0/samples/0/normal: expected an array of 3 numbers"});
    expect_bad("\"radius\": 0.09", "\"radius\": 1e40",
               {"t.json:/clusters/0/samples/0/radius: must be finite"});
    expect_bad("\"trajectory_curvature\": 1.5", "\"trajectory_curvature\": -1e45",
               {"t.json:/clusters/0/samples/0/trajectory_curvature: must be finite"});
    expect_bad("\"features\": {\"curvature\": 1.2, \"speed\": 1}",
               "\"features\": {\"curvature\": 1e99, \"speed\": 1}",
               {"t.json:/clusters/0/samples/0/features/curvature: must be finite"});
    expect_bad("\"count\": 413", "\"count\": 0",
               {"t.json:/clusters/0/samples/0/count: must be >= 1"});
    expect_bad("\"count\": 413", "\"count\": 4294967297",
               {"t.json:/clusters/0/samples/0/count: is out of range"});
    expect_bad("\"frames\": [1, 3]", "\"frames\": [1, 3.5]",
               {"t.json:/frames: expected [first, last]"});
    expect_bad("\"fps\": 24", "\"fps\": \"24\"", {"t.json:/fps: expected a number"});
    expect_bad("\"birth\": 2", "\"birth\": 2.0", {"t.json:/clusters/1/birth: expected an integer"});
    expect_bad("\"split_from\": 0", "\"split_from\": -3",
               {"t.json:/clusters/1/split_from: expected a cluster id or null"});
    expect_bad("\"count\": 413", "\"count\": 413, \"grace\": 1",
               {"t.json:/clusters/0/samples/0/grace: expected true or false"});
}

TEST(TracksIo, GraceSamplesRoundTripAndMayHoldNoPoint) {
    core::Tracks t = sample_tracks();
    t.clusters[0].samples[2].grace = true;
    t.clusters[0].samples[2].count = 0;
    const std::string text = core::encode_tracks(t);
    EXPECT_NE(text.find("\"grace\": true, \"count\": 0"), std::string::npos) << text;
    EXPECT_EQ(text.find("\"grace\": false"), std::string::npos)
        << "only grace samples carry the key";
    const core::Tracks back = core::parse_tracks(text, "t.json");
    EXPECT_TRUE(back.clusters[0].samples[2].grace);
    EXPECT_FALSE(back.clusters[0].samples[1].grace);
    EXPECT_EQ(core::encode_tracks(back), text);
    // A sample without the key is not a grace sample; "grace": false is accepted too.
    std::string explicit_false = text;
    explicit_false.replace(explicit_false.find("\"count\": 414"), 12,
                           "\"grace\": false, \"count\": 414");
    EXPECT_EQ(core::encode_tracks(core::parse_tracks(explicit_false, "t.json")), text);
}

// Many clusters: the text of a few MB that write_tracks sends out in pieces.
core::Tracks many_tracks(int clusters) {
    core::Tracks t = sample_tracks();
    const core::ClusterTrack first = t.clusters[0];
    t.clusters.clear();
    for (int id = 0; id < clusters; ++id) {
        core::ClusterTrack c = first;
        c.id = id;
        for (core::ClusterSample& s : c.samples) s.center.x += float(id);
        t.clusters.push_back(c);
    }
    return t;
}

// Pieces are the head, runs of whole clusters and the closing, and join to the whole text;
// the same pieces at 1 and 2 threads.
TEST(TracksIo, PiecesJoinToTheWholeText) {
    const core::Tracks t = many_tracks(2000);  // 3 samples (4 counted) each: runs of 256 clusters
    const std::string whole = core::encode_tracks(t);
    std::vector<std::vector<std::string>> by_threads;
    for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        std::vector<std::string> pieces;
        core::encode_tracks_in_pieces(t, [&](std::string_view piece) { pieces.emplace_back(piece); });
        ASSERT_EQ(pieces.size(), 2u + 8u) << threads;  // 2000 clusters in 8 runs
        std::string joined;
        for (const std::string& p : pieces) joined += p;
        EXPECT_EQ(joined, whole);
        EXPECT_EQ(pieces.front().substr(pieces.front().size() - 13), "\"clusters\": [");
        for (size_t i = 1; i + 1 < pieces.size(); ++i)
            EXPECT_EQ(pieces[i].substr(pieces[i].size() - 4), "}}]}") << i;  // a cluster's end
        EXPECT_EQ(pieces.back(), "\n ]}\n");
        by_threads.push_back(pieces);
    }
    EXPECT_EQ(by_threads[0], by_threads[1]);
}

// A file of several pieces holds exactly the text; a value that cannot be written, even in a
// late piece after earlier ones went out, leaves no file (and no temporary one) behind.
TEST(TracksIo, WriteTracksInPiecesIsWholeOrNothing) {
    const test::ScratchDir dir;
    core::Tracks t = many_tracks(20000);
    const std::string whole = core::encode_tracks(t);
    ASSERT_GT(whole.size(), size_t(3) << 20);
    core::write_tracks(dir / "tracks.json", t);
    EXPECT_EQ(core::read_file(dir / "tracks.json"), whole);

    // Two bad values in different runs: the first in order is the one named, at any
    // thread count.
    t.clusters[19000].samples[1].radius = std::numeric_limits<float>::infinity();
    t.clusters[19900].samples[0].features[0] = std::nanf("");
    for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        test::expect_error([&] { core::write_tracks(dir / "bad.json", t); },
                           {"cluster 19000 frame 2", "not finite"});
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.json"));
    size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
    EXPECT_EQ(files, 1u);  // tracks.json alone
}

TEST(TracksIo, NonFiniteValuesAreRefused) {
    core::Tracks t = sample_tracks();
    t.clusters[1].samples[0].features[1] = std::nanf("");
    test::expect_error([&] { core::encode_tracks(t); },
                       {"cluster 1 frame 2 feature speed", "not finite"});
}

}  // namespace
}  // namespace mstamp
