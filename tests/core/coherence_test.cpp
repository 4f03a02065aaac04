// Coherence over time in the tracking: grace periods and gap closing keep a cluster's id
// through dips, with the invariants of DESIGN "Coherence over time".
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <glm/geometric.hpp>
#include <map>
#include <set>

#include "core/error.h"
#include "core/cluster/tracking.h"
#include "core/io/tracks_io.h"
#include "tests/core/cluster_scenes.h"

namespace mstamp {
namespace {

using test::Group;

core::ClusterParams params(int grace, int min_points = 1) {
    core::ClusterParams p;
    p.radius = 1.0;
    p.tolerance = 0.3;
    p.max_velocity = 12.0;
    p.min_points = min_points;
    p.grace = grace;
    return p;
}

/// Clusters frames [first, last] of `groups` with the points `keep(frame, index)` selected.
test::Run run(const std::vector<Group>& groups, int first, int last, const core::ClusterParams& p,
              const std::function<bool(int, size_t)>& keep = {}) {
    test::Run out;
    core::SpaceTimeClustering st(p, 24.0);
    for (int f = first; f <= last; ++f) {
        core::Frame frame = test::scene_frame(groups, f, 24.0);
        std::vector<uint8_t> mask;
        if (keep) {
            mask.resize(frame.size());
            for (size_t i = 0; i < frame.size(); ++i) mask[i] = keep(f, i);
        }
        core::FeatureTable features;
        features.frame = f;
        features.point_count = frame.size();
        out.labels.push_back(st.add_frame(frame, mask, features));
        out.frames.push_back(std::move(frame));
    }
    out.tracks = st.finish();
    return out;
}

/// The invariants of grace: a sample that is not grace keeps every guarantee (members within
/// [rmin, rmax], min_points, centre = mean); a grace sample's members (possibly none) all lie
/// within rmax of its centre and match its count; every step moves at most vmax/fps; a track
/// never holds two samples of one frame and ids name one cluster each.
void expect_grace_invariants(const test::Run& r, const core::ClusterParams& p) {
    const double rmin = p.min_radius(), rmax = p.max_radius(), step = p.max_velocity / 24.0,
                 eps = 1e-4;
    const auto& clusters = r.tracks.clusters;
    for (size_t i = 0; i < clusters.size(); ++i) ASSERT_EQ(clusters[i].id, int(i));
    for (size_t fi = 0; fi < r.frames.size(); ++fi) {
        const core::Frame& frame = r.frames[fi];
        std::map<int, std::vector<size_t>> members;
        for (size_t i = 0; i < frame.size(); ++i)
            if (r.labels[fi][i] >= 0) members[r.labels[fi][i]].push_back(i);
        for (const core::ClusterTrack& t : clusters) {
            if (!t.is_alive(frame.frame)) {
                EXPECT_FALSE(members.count(t.id))
                    << "label names cluster " << t.id << " outside its life";
                continue;
            }
            const core::ClusterSample& s = t.at(frame.frame);
            const std::vector<size_t>& m = members[t.id];
            EXPECT_EQ(s.count, int(m.size())) << "cluster " << t.id << " frame " << frame.frame;
            double r_center = 0.0;
            for (size_t i : m)
                r_center = std::max(
                    r_center, glm::length(glm::dvec3(frame.positions[i]) - glm::dvec3(s.center)));
            EXPECT_LE(r_center, rmax + eps) << "cluster " << t.id << " frame " << frame.frame;
            if (s.grace) continue;
            ASSERT_GE(m.size(), size_t(p.min_points))
                << "cluster " << t.id << " frame " << frame.frame;
            glm::dvec3 c(0.0);
            for (size_t i : m) c += glm::dvec3(frame.positions[i]);
            c /= double(m.size());
            double radius = 0.0;
            for (size_t i : m)
                radius = std::max(radius, glm::length(glm::dvec3(frame.positions[i]) - c));
            EXPECT_NEAR(glm::length(c - glm::dvec3(s.center)), 0.0, eps);
            EXPECT_GE(radius, rmin - eps) << "cluster " << t.id << " frame " << frame.frame;
            EXPECT_LE(radius, rmax + eps);
        }
    }
    for (const core::ClusterTrack& t : clusters) {
        ASSERT_EQ(t.samples.size(), size_t(t.death - t.birth + 1));
        for (size_t i = 0; i < t.samples.size(); ++i)
            EXPECT_EQ(t.samples[i].frame, t.birth + int(i));
        for (size_t i = 1; i < t.samples.size(); ++i)
            EXPECT_LE(
                glm::length(glm::dvec3(t.samples[i].center) - glm::dvec3(t.samples[i - 1].center)),
                step + eps)
                << "cluster " << t.id << " frame " << t.samples[i].frame;
    }
}

/// One blob of 120 points drifting along x.
std::vector<Group> drifting_blob() {
    std::vector<Group> g(1);
    g[0].offsets = test::ball_offsets(120, 0.95, 3);
    g[0].center = [](int f) { return glm::dvec3(0.1 * f, 0.0, 0.0); };
    return g;
}

size_t grace_count(const core::ClusterTrack& t) {
    return size_t(std::count_if(t.samples.begin(), t.samples.end(),
                                [](const core::ClusterSample& s) { return s.grace; }));
}

TEST(Grace, AClusterKeepsItsIdThroughADipBelowMinPoints) {
    // Frames 10 and 11 select only a quarter of the blob: below min_points.
    auto keep = [](int f, size_t i) { return !(f == 10 || f == 11) || i % 4 == 0; };
    const test::Run plain = run(drifting_blob(), 1, 20, params(0, 50), keep);
    EXPECT_GE(plain.tracks.clusters.size(), 2u) << "without grace the dip ends the cluster";
    const test::Run held = run(drifting_blob(), 1, 20, params(3, 50), keep);
    ASSERT_EQ(held.tracks.clusters.size(), 1u);
    const core::ClusterTrack& t = held.tracks.clusters[0];
    EXPECT_EQ(t.birth, 1);
    EXPECT_EQ(t.death, 20);
    for (const core::ClusterSample& s : t.samples)
        EXPECT_EQ(s.grace, s.frame == 10 || s.frame == 11) << s.frame;
    EXPECT_EQ(t.at(10).count, 30);  // it kept the points it still had
    expect_grace_invariants(held, params(3, 50));
}

TEST(Grace, AClusterWithoutPointsIsAdvectedAndRecovers) {
    auto keep = [](int f, size_t) { return f < 8 || f > 10; };  // nothing selected in 8-10
    const core::ClusterParams p = params(3);
    const test::Run r = run(drifting_blob(), 1, 16, p, keep);
    ASSERT_EQ(r.tracks.clusters.size(), 1u);
    const core::ClusterTrack& t = r.tracks.clusters[0];
    EXPECT_EQ(grace_count(t), 3u);
    for (int f = 8; f <= 10; ++f) {
        EXPECT_TRUE(t.at(f).grace);
        EXPECT_EQ(t.at(f).count, 0);
        // Advected by its velocity (0.1 a frame along x), radius carried.
        EXPECT_NEAR(t.at(f).center.x, t.at(7).center.x + 0.1f * float(f - 7), 1e-3f);
        EXPECT_EQ(t.at(f).radius, t.at(7).radius);
    }
    EXPECT_FALSE(t.at(11).grace);
    EXPECT_EQ(t.at(11).count, 120);
    expect_grace_invariants(r, p);
}

TEST(Grace, WhenGraceRunsOutTheClusterEndsAfterItsGraceSamples) {
    std::vector<Group> g = drifting_blob();
    g[0].last = 9;  // the blob is gone from frame 10
    const core::ClusterParams p = params(4);
    const test::Run r = run(g, 1, 20, p);
    ASSERT_EQ(r.tracks.clusters.size(), 1u);
    const core::ClusterTrack& t = r.tracks.clusters[0];
    EXPECT_EQ(t.death, 13);  // 9 + 4 grace frames
    EXPECT_EQ(grace_count(t), 4u);
    for (int f = 10; f <= 13; ++f) EXPECT_TRUE(t.at(f).grace);
    expect_grace_invariants(r, p);
}

TEST(Grace, AClusterBornWhereOneEndedTakesItsIdBack) {
    // The blob is gone in frames 10-13: grace 2 holds the cluster through 10-11, it ends, and
    // when the blob comes back where it would be (frame 14, two frames after the end) the
    // new cluster takes the id back, the frames between filled with interpolated samples.
    std::vector<Group> g = drifting_blob();
    auto keep = [](int f, size_t) { return f < 10 || f > 13; };
    const core::ClusterParams p = params(2);
    const test::Run closed = run(g, 1, 20, p, keep);
    ASSERT_EQ(closed.tracks.clusters.size(), 1u);
    const core::ClusterTrack& t = closed.tracks.clusters[0];
    EXPECT_EQ(t.death, 20);
    EXPECT_EQ(grace_count(t), 4u);
    for (int f = 10; f <= 13; ++f) {
        EXPECT_TRUE(t.at(f).grace) << f;
        EXPECT_EQ(t.at(f).count, 0);
    }
    EXPECT_FALSE(t.merge_into.has_value());
    expect_grace_invariants(closed, p);
    // One frame more than the window (grace frames held + grace frames after the end): a new id.
    auto longer = [](int f, size_t) { return f < 10 || f > 14; };
    const test::Run apart = run(g, 1, 20, p, longer);
    EXPECT_EQ(apart.tracks.clusters.size(), 2u);
    expect_grace_invariants(apart, p);
}

TEST(Grace, ABlobAppearingElsewhereGetsANewId) {
    std::vector<Group> g(2);
    g[0].offsets = test::ball_offsets(120, 0.95, 3);
    g[0].center = [](int f) { return glm::dvec3(0.1 * f, 0.0, 0.0); };
    g[0].last = 8;
    g[1].offsets = test::ball_offsets(120, 0.95, 4);
    g[1].center = [](int f) { return glm::dvec3(0.1 * f, 6.0, 0.0); };  // beyond vmax reach
    g[1].first = 10;
    const core::ClusterParams p = params(4);
    const test::Run r = run(g, 1, 16, p);
    ASSERT_EQ(r.tracks.clusters.size(), 2u);
    EXPECT_EQ(r.tracks.clusters[0].death, 12);
    EXPECT_EQ(r.tracks.clusters[1].birth, 10);
    expect_grace_invariants(r, p);
}

/// Blobs drifting, shrinking and blinking: flicker, dips and gaps of every length.
std::vector<Group> flickering_groups() {
    std::vector<Group> g;
    for (int b = 0; b < 10; ++b) {
        Group grp;
        grp.offsets = test::ball_offsets(60 + 15 * (b % 4), 0.8 + 0.05 * (b % 3), 200 + b);
        const double phase = b * 0.7, cx = (b % 5) * 2.7, cy = (b / 5) * 2.7;
        grp.center = [=](int f) {
            return glm::dvec3(cx + 0.5 * std::sin(0.25 * f + phase), cy + 0.05 * f,
                              0.4 * std::cos(0.2 * f + phase));
        };
        grp.first = b % 4;
        grp.last = 30 - b % 5;
        g.push_back(grp);
    }
    return g;
}

bool flicker(int f, size_t i) {
    return test::hash01(uint64_t(f), i) > 0.35 && (f + int(i / 90)) % 9 != 0;
}

TEST(Grace, InvariantsHoldOnAFlickeringScene) {
    for (int grace : {1, 3, 6}) {
        const core::ClusterParams p = params(grace, 20);
        const test::Run r = run(flickering_groups(), 0, 30, p, flicker);
        expect_grace_invariants(r, p);
        // Longer lives than the plain algorithm on the same input.
        const test::Run plain = run(flickering_groups(), 0, 30, params(0, 20), flicker);
        EXPECT_LT(r.tracks.clusters.size(), plain.tracks.clusters.size()) << "grace " << grace;
    }
}

TEST(Grace, SameBytesForOneAndTwoThreads) {
    const core::ClusterParams p = params(3, 20);
    test::Run one, two;
    tbb::task_arena(1).execute([&] { one = run(flickering_groups(), 0, 30, p, flicker); });
    tbb::task_arena(2).execute([&] { two = run(flickering_groups(), 0, 30, p, flicker); });
    EXPECT_EQ(core::encode_tracks(one.tracks), core::encode_tracks(two.tracks));
    EXPECT_EQ(one.labels, two.labels);
}

TEST(Grace, TracksKeepGraceThroughTheirFile) {
    const core::ClusterParams p = params(3, 20);
    const test::Run r = run(flickering_groups(), 0, 30, p, flicker);
    size_t graced = 0;
    for (const core::ClusterTrack& t : r.tracks.clusters) graced += grace_count(t);
    ASSERT_GT(graced, 0u);
    const std::string text = core::encode_tracks(r.tracks);
    const core::Tracks back = core::parse_tracks(text, "t.json");
    EXPECT_EQ(back.params.grace, 3);
    EXPECT_EQ(core::encode_tracks(back), text);
    // Without grace nothing of it is written: plain runs keep their bytes.
    const test::Run plain = run(flickering_groups(), 0, 30, params(0, 20), flicker);
    EXPECT_EQ(core::encode_tracks(plain.tracks).find("grace"), std::string::npos);
}

TEST(Grace, RejectsNegativeGrace) {
    EXPECT_THROW(core::SpaceTimeClustering(params(-1), 24.0), Error);
}

}  // namespace
}  // namespace mstamp
