// Coherence figures of tracks: lives, one-frame clusters, births per live cluster-frame, events.
#include "core/cluster/track_stats.h"

#include <gtest/gtest.h>

namespace mstamp {
namespace {

core::ClusterTrack track(int id, int birth, int death, int grace_frames = 0) {
    core::ClusterTrack t;
    t.id = id;
    t.birth = birth;
    t.death = death;
    for (int f = birth; f <= death; ++f) {
        core::ClusterSample s;
        s.frame = f;
        s.radius = 1.0f;
        s.count = 5;
        s.grace = f > death - grace_frames;
        t.samples.push_back(s);
    }
    return t;
}

TEST(TrackFigures, LivesBirthsAndEventsOfKnownTracks) {
    core::Tracks tracks;
    tracks.first_frame = 1;
    tracks.last_frame = 10;
    tracks.clusters = {track(0, 1, 10), track(1, 1, 4, 2), track(2, 5, 5), track(3, 6, 10)};
    tracks.clusters[2].split_from = 0;
    tracks.clusters[1].merge_into = 0;
    const core::TrackFigures f = core::track_figures(tracks);
    EXPECT_EQ(f.clusters, 4u);
    EXPECT_DOUBLE_EQ(f.life_median, 4.5);  // lives 10, 4, 1, 5
    EXPECT_DOUBLE_EQ(f.life_mean, 5.0);
    EXPECT_EQ(f.one_frame, 1u);
    EXPECT_EQ(f.births, 2u);  // born after the first frame
    EXPECT_EQ(f.deaths, 2u);  // ended before the last
    EXPECT_EQ(f.live_cluster_frames, 20u);
    EXPECT_DOUBLE_EQ(f.births_per_live_cluster_frame, 0.1);
    EXPECT_EQ(f.splits, 1u);
    EXPECT_EQ(f.merges, 1u);
    EXPECT_EQ(f.grace_samples, 2u);
    ASSERT_EQ(f.alive.size(), 10u);
    EXPECT_EQ(f.alive, (std::vector<int>(10, 2)));
    EXPECT_EQ(f.born, (std::vector<int>{0, 0, 0, 0, 1, 1, 0, 0, 0, 0}));
    EXPECT_EQ(f.ended, (std::vector<int>{0, 0, 0, 1, 1, 0, 0, 0, 0, 0}));
    EXPECT_EQ(f.split[4], 1);
    EXPECT_EQ(f.merged[3], 1);
}

TEST(TrackFigures, EmptyTracksGiveZeros) {
    core::Tracks tracks;
    tracks.first_frame = 1;
    tracks.last_frame = 0;
    const core::TrackFigures f = core::track_figures(tracks);
    EXPECT_EQ(f.clusters, 0u);
    EXPECT_EQ(f.life_median, 0.0);
    EXPECT_EQ(f.births_per_live_cluster_frame, 0.0);
    EXPECT_TRUE(f.alive.empty());
}

}  // namespace
}  // namespace mstamp
