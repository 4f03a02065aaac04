// Space-time clustering on synthetic animations: invariants, events, velocity modes, determinism.
#include "core/cluster/tracking.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <glm/geometric.hpp>
#include <map>
#include <tuple>

#include "core/cluster/centre_grid.h"
#include "core/io/tracks_io.h"
#include "tests/core/cluster_scenes.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

using test::Group;

core::ClusterParams params(double vmax, core::VelocityMode mode = core::VelocityMode::Points) {
    core::ClusterParams p;
    p.radius = 1.0;
    p.tolerance = 0.3;
    p.max_velocity = vmax;
    p.velocity = mode;
    return p;
}

/// Points evenly along a thin rod of the given half length (x axis).
std::vector<glm::vec3> rod(int n, double half_length, uint64_t seed) {
    std::vector<glm::vec3> out;
    for (int i = 0; i < n; ++i)
        out.push_back(glm::vec3(float(-half_length + 2 * half_length * (i + 0.5) / n),
                                float(0.05 * test::hash01(seed, 2 * i)),
                                float(0.05 * test::hash01(seed, 2 * i + 1))));
    return out;
}

/// Checks every invariant of DESIGN "Space-time clustering" against the labels: each sample's
/// centre, count and radius recomputed from its members, rmin <= radius <= rmax, successive
/// centres at most vmax/fps apart, labels only naming live clusters, events naming clusters
/// alive on the neighbouring frame.
void expect_invariants(const test::Run& run, const core::ClusterParams& p, double fps) {
    const double rmin = p.min_radius(), rmax = p.max_radius(), step = p.max_velocity / fps;
    const double eps = 1e-5 * std::max(1.0, rmax);
    const auto& clusters = run.tracks.clusters;
    for (size_t i = 0; i < clusters.size(); ++i) ASSERT_EQ(clusters[i].id, int(i));
    for (size_t fi = 0; fi < run.frames.size(); ++fi) {
        const core::Frame& frame = run.frames[fi];
        std::map<int, std::vector<size_t>> members;
        for (size_t i = 0; i < frame.size(); ++i)
            if (run.labels[fi][i] >= 0) members[run.labels[fi][i]].push_back(i);
        for (const auto& [id, m] : members) {
            ASSERT_LT(size_t(id), clusters.size());
            const core::ClusterTrack& t = clusters[size_t(id)];
            ASSERT_TRUE(t.is_alive(frame.frame))
                << "label names cluster " << id << " outside its life";
            const core::ClusterSample& s = t.at(frame.frame);
            EXPECT_EQ(s.count, int(m.size()));
            glm::dvec3 c(0.0);
            for (size_t i : m) c += glm::dvec3(frame.positions[i]);
            c /= double(m.size());
            double r = 0.0;
            for (size_t i : m) r = std::max(r, glm::length(glm::dvec3(frame.positions[i]) - c));
            EXPECT_NEAR(glm::length(c - glm::dvec3(s.center)), 0.0, eps)
                << "cluster " << id << " frame " << frame.frame;
            EXPECT_GE(r, rmin - eps) << "cluster " << id << " frame " << frame.frame;
            EXPECT_LE(r, rmax + eps) << "cluster " << id << " frame " << frame.frame;
            EXPECT_NEAR(r, double(s.radius), eps);
        }
        for (const core::ClusterTrack& t : clusters)
            if (t.is_alive(frame.frame)) {
                EXPECT_TRUE(members.count(t.id)) << "cluster " << t.id << " has no points";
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
        if (t.split_from) {
            EXPECT_TRUE(clusters[size_t(*t.split_from)].is_alive(t.birth - 1));
        }
        if (t.merge_into) {
            EXPECT_TRUE(clusters[size_t(*t.merge_into)].is_alive(t.death + 1));
        }
    }
}

test::Run run_groups(const std::vector<Group>& groups, int first, int last,
                     const core::ClusterParams& p, double fps = 24) {
    return test::run_clustering([&](int f) { return test::scene_frame(groups, f, fps); }, first,
                                last, p, fps);
}

TEST(Tracking, SingleMovingBlobKeepsOneIdForTheWholeSequence) {
    std::vector<Group> g(1);
    g[0].offsets = test::ball_offsets(300, 0.9, 7);
    g[0].center = [](int f) { return glm::dvec3(0.15 * f, 0.05 * f, 0.0); };
    const core::ClusterParams p = params(12);
    const test::Run run = run_groups(g, 1, 30, p);
    ASSERT_EQ(run.tracks.clusters.size(), 1u);
    const core::ClusterTrack& t = run.tracks.clusters[0];
    EXPECT_EQ(t.birth, 1);
    EXPECT_EQ(t.death, 30);
    EXPECT_EQ(t.samples.back().count, 300);
    for (const auto& s : t.samples)
        EXPECT_NEAR(glm::length(glm::dvec3(s.center) - g[0].center(s.frame)), 0.0, 0.1) << s.frame;
    expect_invariants(run, p, 24);
}

TEST(Tracking, SeparatingBlobsGiveASplit) {
    std::vector<Group> g(2);
    g[0].offsets = test::ball_offsets(200, 0.8, 1);
    g[1].offsets = test::ball_offsets(200, 0.8, 2);
    g[0].center = [](int f) { return glm::dvec3(-0.1 * std::max(0, f), 0, 0); };
    g[1].center = [](int f) { return glm::dvec3(0.1 * std::max(0, f), 0, 0); };
    const core::ClusterParams p = params(36);
    const test::Run run = run_groups(g, 0, 30, p);
    // One cluster holds both while they overlap; later clusters split from it.
    const core::ClusterTrack& first = run.tracks.clusters.at(0);
    EXPECT_EQ(first.birth, 0);
    EXPECT_EQ(first.samples.front().count, 400);
    int splits = 0;
    for (const auto& t : run.tracks.clusters)
        if (t.split_from && *t.split_from == 0) {
            ++splits;
            EXPECT_GT(t.birth, 0);
        }
    EXPECT_GE(splits, 1);
    // At the end each blob carries at least one cluster.
    bool left = false, right = false;
    for (const auto& t : run.tracks.clusters)
        if (t.is_alive(30)) (t.at(30).center.x < 0 ? left : right) = true;
    EXPECT_TRUE(left && right);
    expect_invariants(run, p, 24);
}

TEST(Tracking, MeetingStreamsGiveAMerge) {
    // A moving stream runs into a resting one: the resting cluster is squeezed below rmin
    // and merges into the moving one.
    std::vector<Group> g(2);
    g[0].offsets = rod(110, 1.1, 1);
    g[1].offsets = rod(80, 0.8, 2);
    g[0].center = [](int) { return glm::dvec3(0, 0, 0); };
    g[1].center = [](int f) { return glm::dvec3(std::max(0.0, 3.5 - 0.1 * f), 0, 0); };
    const core::ClusterParams p = params(36);
    const test::Run run = run_groups(g, 0, 45, p);
    ASSERT_EQ(run.tracks.clusters.size(), 2u);
    const auto& c = run.tracks.clusters;
    const core::ClusterTrack& resting = c[0].samples.front().center.x < 1.0f ? c[0] : c[1];
    const core::ClusterTrack& moving = &resting == &c[0] ? c[1] : c[0];
    EXPECT_LT(resting.death, 45);
    ASSERT_TRUE(resting.merge_into.has_value());
    EXPECT_EQ(*resting.merge_into, moving.id);
    EXPECT_EQ(moving.death, 45);
    EXPECT_EQ(moving.samples.back().count, 190);
    expect_invariants(run, p, 24);
}

TEST(Tracking, BlobAppearingMidSequenceIsBornThere) {
    std::vector<Group> g(2);
    g[0].offsets = test::ball_offsets(200, 0.9, 3);
    g[0].center = [](int f) { return glm::dvec3(0.1 * f, 0, 0); };
    g[1].offsets = test::ball_offsets(150, 0.8, 4);
    g[1].center = [](int f) { return glm::dvec3(10.0, 0.1 * f, 0); };
    g[1].first = 8;
    const core::ClusterParams p = params(12);
    const test::Run run = run_groups(g, 1, 20, p);
    ASSERT_EQ(run.tracks.clusters.size(), 2u);
    EXPECT_EQ(run.tracks.clusters[0].birth, 1);
    EXPECT_EQ(run.tracks.clusters[1].birth, 8);
    EXPECT_EQ(run.tracks.clusters[1].death, 20);
    EXPECT_FALSE(run.tracks.clusters[1].split_from.has_value());
    EXPECT_NEAR(run.tracks.clusters[1].samples[0].center.x, 10.0f, 0.1f);
    expect_invariants(run, p, 24);
}

TEST(Tracking, VanishingPointsEndTheirCluster) {
    std::vector<Group> g(2);
    g[0].offsets = test::ball_offsets(200, 0.9, 5);
    g[0].center = [](int f) { return glm::dvec3(0.1 * f, 0, 0); };
    g[1].offsets = test::ball_offsets(200, 0.9, 6);
    g[1].center = [](int f) { return glm::dvec3(-6.0, -0.1 * f, 0); };
    g[1].last = 11;
    const core::ClusterParams p = params(12);
    const test::Run run = run_groups(g, 1, 20, p);
    ASSERT_EQ(run.tracks.clusters.size(), 2u);
    const auto& c = run.tracks.clusters;
    const core::ClusterTrack& gone = c[0].samples[0].center.x < -3 ? c[0] : c[1];
    const core::ClusterTrack& kept = &gone == &c[0] ? c[1] : c[0];
    EXPECT_EQ(gone.death, 11);
    EXPECT_FALSE(gone.merge_into.has_value());
    EXPECT_EQ(kept.death, 20);
    expect_invariants(run, p, 24);
}

TEST(Tracking, PointsModeFollowsATranslatingBlob) {
    // The blob moves farther than rmax + its radius every frame: only its point velocities
    // can follow it.
    std::vector<Group> g(1);
    g[0].offsets = test::ball_offsets(250, 0.9, 8);
    g[0].center = [](int f) { return glm::dvec3(2.4 * f, 0.0, 0.6 * f); };
    const double fps = 24, vmax = 3.0 * fps;
    const test::Run points = run_groups(g, 1, 15, params(vmax, core::VelocityMode::Points), fps);
    ASSERT_EQ(points.tracks.clusters.size(), 1u);
    EXPECT_EQ(points.tracks.clusters[0].death, 15);
    for (const auto& s : points.tracks.clusters[0].samples)
        EXPECT_NEAR(glm::length(glm::dvec3(s.center) - g[0].center(s.frame)), 0.0, 0.1);
    expect_invariants(points, params(vmax), fps);
    // Cluster velocity starts at zero and loses the blob at once.
    const test::Run cluster = run_groups(g, 1, 15, params(vmax, core::VelocityMode::Cluster), fps);
    EXPECT_GT(cluster.tracks.clusters.size(), 1u);
    EXPECT_EQ(cluster.tracks.clusters[0].death, 1);
}

/// A sheet of vertices over x in [0, 8], z in [0, 2]; a bump of radius 0.45 slides along x,
/// accelerating from rest; vertices only move vertically. The bump is selected.
struct Wrinkle {
    static constexpr double kSpacing = 0.05;
    static double bump_x(int f) {
        const double t = f;  // accelerates to 0.35 per frame over 12 frames, then steady
        return t < 12 ? 1.0 + 0.35 * t * t / 24.0 : 1.0 + 0.35 * 6.0 + 0.35 * (t - 12);
    }
    static double height(double x, double z, int f) {
        const double dx = x - bump_x(f), dz = z - 1.0;
        return 0.3 * std::exp(-(dx * dx + dz * dz) / (2 * 0.2 * 0.2));
    }
    core::Frame frame(int f, double fps) const {
        core::Frame frame;
        frame.frame = f;
        for (int i = 0; i <= 160; ++i)
            for (int k = 0; k <= 40; ++k) {
                const double x = i * kSpacing, z = k * kSpacing;
                const double y = height(x, z, f);
                frame.positions.push_back(glm::vec3(float(x), float(y), float(z)));
                frame.velocities.push_back(glm::vec3(
                    0.0f, float((height(x, z, f + 1) - height(x, z, f - 1)) * 0.5 * fps), 0.0f));
            }
        return frame;
    }
    static std::vector<uint8_t> select(const core::Frame& frame) {
        std::vector<uint8_t> s(frame.size());
        for (size_t i = 0; i < frame.size(); ++i) s[i] = frame.positions[i].y > 0.05f;
        return s;
    }
};

test::Run run_wrinkle(core::VelocityMode mode, int last) {
    const double fps = 24;
    core::ClusterParams p;
    p.radius = 0.4;
    p.tolerance = 0.3;
    p.max_velocity = 0.5 * fps;
    p.velocity = mode;
    Wrinkle w;
    test::Run run;
    core::SpaceTimeClustering st(p, fps);
    for (int f = 0; f <= last; ++f) {
        core::Frame frame = w.frame(f, fps);
        core::FeatureTable features;
        features.point_count = frame.size();
        run.labels.push_back(st.add_frame(frame, Wrinkle::select(frame), features));
        run.frames.push_back(std::move(frame));
    }
    run.tracks = st.finish();
    return run;
}

TEST(Tracking, ClusterModeTracksABumpSlidingOverASheet) {
    const int last = 24;
    const test::Run run = run_wrinkle(core::VelocityMode::Cluster, last);
    ASSERT_GE(run.tracks.clusters.size(), 1u);
    const core::ClusterTrack& t = run.tracks.clusters[0];
    EXPECT_EQ(t.birth, 0);
    EXPECT_EQ(t.death, last);
    for (const auto& s : t.samples)
        EXPECT_NEAR(s.center.x, Wrinkle::bump_x(s.frame), 0.1) << s.frame;
    // The point velocities are vertical: following them loses the sliding bump.
    const test::Run points = run_wrinkle(core::VelocityMode::Points, last);
    EXPECT_LT(points.tracks.clusters[0].death, last);
    core::ClusterParams p;
    p.radius = 0.4;
    p.max_velocity = 12;
    expect_invariants(run, p, 24);
}

TEST(Tracking, IsolatedPointsStayUnclustered) {
    std::vector<Group> g(1);
    g[0].offsets = test::ball_offsets(200, 0.9, 9);
    g[0].center = [](int f) { return glm::dvec3(0.1 * f, 0, 0); };
    const core::ClusterParams p = params(12);
    // Each stray point is farther than 2·rmax from everything else.
    for (int k = 0; k < 6; ++k) {
        Group s;
        s.offsets = {glm::vec3(0.0f)};
        s.center = [k](int f) { return glm::dvec3(5.0 + 3.0 * k, 4.0, 0.02 * f); };
        g.push_back(s);
    }
    const test::Run run = run_groups(g, 1, 10, p);
    ASSERT_EQ(run.tracks.clusters.size(), 1u);
    for (const auto& labels : run.labels)
        for (size_t i = 200; i < labels.size(); ++i) EXPECT_EQ(labels[i], -1);
    expect_invariants(run, p, 24);
}

/// Many blobs drifting through a swirl, appearing and vanishing: a small flowing scene.
std::vector<Group> flowing_groups() {
    std::vector<Group> g;
    for (int b = 0; b < 12; ++b) {
        Group grp;
        grp.offsets = test::ball_offsets(60 + 20 * (b % 4), 0.7 + 0.1 * (b % 3), 100 + b);
        const double phase = b * 0.9, cx = (b % 4) * 2.6, cy = (b / 4) * 2.6;
        grp.center = [=](int f) {
            return glm::dvec3(cx + 0.6 * std::sin(0.2 * f + phase), cy + 0.08 * f,
                              0.5 * std::cos(0.15 * f + phase));
        };
        grp.first = b % 5;
        grp.last = 20 - b % 3;
        g.push_back(grp);
    }
    return g;
}

TEST(Tracking, InvariantsHoldOnAFlowingScene) {
    const core::ClusterParams p = params(6);
    const test::Run run = run_groups(flowing_groups(), 0, 20, p);
    EXPECT_GE(run.tracks.clusters.size(), 12u);
    expect_invariants(run, p, 24);
}

TEST(Tracking, SameBytesForOneAndTwoThreads) {
    const core::ClusterParams p = params(6);
    const std::vector<Group> g = flowing_groups();
    test::Run one, two;
    tbb::task_arena(1).execute([&] { one = run_groups(g, 0, 20, p); });
    tbb::task_arena(2).execute([&] { two = run_groups(g, 0, 20, p); });
    EXPECT_EQ(core::encode_tracks(one.tracks), core::encode_tracks(two.tracks));
    EXPECT_EQ(one.labels, two.labels);
}

TEST(Tracking, SamplesHoldMemberMeans) {
    // Two blobs of distinct feature values, normals and velocities.
    const double fps = 24;
    core::ClusterParams p = params(12);
    core::SpaceTimeClustering st(p, fps);
    const std::vector<glm::vec3> a = test::ball_offsets(100, 0.9, 11),
                                 b = test::ball_offsets(80, 0.8, 12);
    for (int f = 1; f <= 3; ++f) {
        core::Frame frame;
        frame.frame = f;
        core::FeatureTable features;
        features.frame = f;
        features.columns = {{"heat", {}}, {"P.x", {}}};
        for (const glm::vec3& o : a) {
            frame.positions.push_back(o + glm::vec3(0.1f * float(f), 0, 0));
            frame.velocities.push_back({2.4f, 0, 0});
            frame.normals.push_back({0, 1, 0});
            features.columns[0].values.push_back(3.0f);
        }
        for (const glm::vec3& o : b) {
            frame.positions.push_back(o + glm::vec3(8, 0, 0));
            frame.velocities.push_back({0, 0, 0});
            frame.normals.push_back(o.x > 0 ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1));
            features.columns[0].values.push_back(o.x > 0 ? 1.0f : 5.0f);
        }
        for (const glm::vec3& pos : frame.positions) features.columns[1].values.push_back(pos.x);
        features.point_count = frame.size();
        st.add_frame(frame, {}, features);
    }
    const core::Tracks tracks = st.finish();
    ASSERT_EQ(tracks.clusters.size(), 2u);
    ASSERT_EQ(tracks.feature_names, (std::vector<std::string>{"heat", "P.x"}));
    const core::ClusterSample& sa = tracks.clusters[0].samples.back();
    EXPECT_EQ(sa.count, 100);
    EXPECT_FLOAT_EQ(sa.features[0], 3.0f);
    EXPECT_NEAR(sa.features[1], sa.center.x, 1e-5);
    EXPECT_NEAR(sa.point_velocity.x, 2.4f, 1e-5);
    EXPECT_NEAR(sa.velocity.x, 2.4f, 1e-5);
    EXPECT_NEAR(sa.cluster_velocity.x, 0.1f * 24, 1e-3);  // moves 0.1 per frame
    EXPECT_NEAR(glm::length(sa.normal - glm::vec3(0, 1, 0)), 0.0f, 1e-6);
    const core::ClusterSample& sb = tracks.clusters[1].samples.back();
    int plus = 0;
    for (const glm::vec3& o : b) plus += o.x > 0;
    const double heat = (plus * 1.0 + (80 - plus) * 5.0) / 80.0;
    EXPECT_NEAR(sb.features[0], heat, 1e-5);
    const glm::dvec3 n = glm::normalize(glm::dvec3(plus, 0, 80 - plus));
    EXPECT_NEAR(glm::length(glm::dvec3(sb.normal) - n), 0.0, 1e-5);
    EXPECT_EQ(glm::length(sb.cluster_velocity), 0.0f);
}

TEST(Tracking, TrajectoryCurvatureOfACircleIsItsInverseRadius) {
    std::vector<Group> g(1);
    g[0].offsets = test::ball_offsets(150, 0.9, 13);
    const double rc = 5.0;
    g[0].center = [rc](int f) {
        return glm::dvec3(rc * std::cos(0.05 * f), rc * std::sin(0.05 * f), 0);
    };
    const test::Run run = run_groups(g, 0, 30, params(12));
    ASSERT_EQ(run.tracks.clusters.size(), 1u);
    for (const auto& s : run.tracks.clusters[0].samples)
        EXPECT_NEAR(s.trajectory_curvature, 1.0 / rc, 0.01);
    // A straight path has none.
    g[0].center = [](int f) { return glm::dvec3(0.2 * f, 0.1 * f, 0); };
    const test::Run line = run_groups(g, 0, 10, params(12));
    for (const auto& s : line.tracks.clusters[0].samples)
        EXPECT_NEAR(s.trajectory_curvature, 0.0, 1e-3);
}

TEST(Tracking, EmptySelectionOnSomeFramesIsFine) {
    const double fps = 24;
    core::SpaceTimeClustering st(params(12), fps);
    std::vector<Group> g(1);
    g[0].offsets = test::ball_offsets(100, 0.9, 14);
    g[0].center = [](int f) { return glm::dvec3(0.1 * f, 0, 0); };
    for (int f = 1; f <= 6; ++f) {
        const core::Frame frame = test::scene_frame(g, f, fps);
        core::FeatureTable features;
        features.point_count = frame.size();
        const std::vector<uint8_t> sel(frame.size(), f == 3 || f == 4 ? 0 : 1);
        const std::vector<int32_t> labels = st.add_frame(frame, sel, features);
        if (f == 3) {
            EXPECT_EQ(*std::max_element(labels.begin(), labels.end()), -1);
        }
    }
    const core::Tracks tracks = st.finish();
    ASSERT_EQ(tracks.clusters.size(), 2u);
    EXPECT_EQ(tracks.clusters[0].death, 2);
    EXPECT_EQ(tracks.clusters[1].birth, 5);
}

TEST(Tracking, RejectsBadParametersAndInconsistentFrames) {
    core::ClusterParams p = params(12);
    p.radius = 0;
    test::expect_error([&] { core::validate_cluster_params(p, "here"); },
                       {"here", "radius must be > 0, got 0"});
    p = params(12);
    p.tolerance = 1.0;
    test::expect_error([&] { core::validate_cluster_params(p, "here"); },
                       {"tolerance must be in [0, 1), got 1"});
    p = params(-1);
    test::expect_error([&] { core::validate_cluster_params(p, "here"); },
                       {"max velocity must be > 0, got -1"});

    core::SpaceTimeClustering st(params(12), 24);
    std::vector<Group> g(1);
    g[0].offsets = test::ball_offsets(50, 0.9, 15);
    g[0].center = [](int) { return glm::dvec3(0.0); };
    core::FeatureTable features;
    features.point_count = 50;
    features.columns = {{"heat", std::vector<float>(50, 1.0f)}};
    st.add_frame(test::scene_frame(g, 1, 24), {}, features);
    test::expect_error([&] { st.add_frame(test::scene_frame(g, 3, 24), {}, features); },
                       {"frame 3", "frames must follow each other"});
    core::FeatureTable other = features;
    other.columns[0].name = "cold";
    test::expect_error([&] { st.add_frame(test::scene_frame(g, 2, 24), {}, other); },
                       {"frame 2", "feature column 'heat' is missing"});
    test::expect_error(
        [&] { st.add_frame(test::scene_frame(g, 2, 24), std::vector<uint8_t>(3, 1), features); },
        {"selection has 3 entries, frame has 50 points"});
    core::Frame still = test::scene_frame(g, 2, 24);
    still.velocities.clear();
    test::expect_error([&] { st.add_frame(still, {}, features); }, {"frame 2", "no velocities"});
}

}  // namespace
/// The (index, x, y, z) entries a cell lists, padding left out.
std::vector<std::tuple<uint32_t, float, float, float>> listed(const core::CentreGrid::Cell& cell) {
    std::vector<std::tuple<uint32_t, float, float, float>> out;
    for (size_t b = 0; b < cell.count; ++b)
        for (size_t l = 0; l < core::CentreGrid::kLanes; ++l)
            if (cell.blocks[b].index[l] != UINT32_MAX)
                out.emplace_back(cell.blocks[b].index[l], cell.blocks[b].x[l], cell.blocks[b].y[l],
                                 cell.blocks[b].z[l]);
    return out;
}

TEST(CentreGrid, RebuiltInPlaceListsEveryCentreWithinReachInIndexOrderAsAFreshGrid) {
    auto random_centres = [](size_t n, double extent, uint64_t seed) {
        std::vector<glm::dvec3> c(n);
        for (size_t i = 0; i < n; ++i)
            c[i] = glm::dvec3(test::hash01(seed, 3 * i), test::hash01(seed, 3 * i + 1),
                              test::hash01(seed, 3 * i + 2)) *
                   extent;
        return c;
    };
    const double reach = 0.8;
    // A first, larger and wider set leaves its buffers behind for the second.
    core::CentreGrid reused(random_centres(900, 20.0, 1), reach);
    const std::vector<glm::dvec3> centres = random_centres(60, 6.0, 2);
    reused.rebuild(centres, reach);
    const core::CentreGrid fresh(centres, reach);
    for (size_t q = 0; q < 3000; ++q) {
        const glm::vec3 x(glm::dvec3(test::hash01(3, 3 * q), test::hash01(3, 3 * q + 1),
                                     test::hash01(3, 3 * q + 2)) *
                              7.0 -
                          glm::dvec3(0.5));
        const auto got = listed(reused.near(x));
        ASSERT_EQ(got, listed(fresh.near(x)));
        for (size_t i = 1; i < got.size(); ++i)
            ASSERT_LT(std::get<0>(got[i - 1]), std::get<0>(got[i]));
        for (size_t c = 0; c < centres.size(); ++c) {
            if (glm::length(glm::dvec3(x) - centres[c]) > reach) continue;
            const bool found = std::any_of(got.begin(), got.end(),
                                           [&](const auto& e) { return std::get<0>(e) == c; });
            ASSERT_TRUE(found) << "centre " << c << " within reach of query " << q;
        }
    }
}

}  // namespace mstamp
