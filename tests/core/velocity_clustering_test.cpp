// Velocity-aware clustering: two interpenetrating jets separate under a velocity spread bound.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <vector>

#include "core/error.h"
#include "core/cluster/spatial_clustering.h"
#include "core/cluster/tracking.h"
#include "core/io/tracks_io.h"
#include "tests/core/cluster_scenes.h"

namespace mstamp {
namespace {

constexpr double kFps = 24.0;
constexpr int kFrames = 12;
constexpr size_t kPerJet = 3000;

/// Two jets filling the same box 6 x 1 x 1: jet 0 flows along +x at 2 units/s, jet 1 along
/// -x, each point with a small fixed velocity jitter (0.15 units/s at most per axis). The
/// points of jet j are j*kPerJet .. (j+1)*kPerJet-1.
core::Frame jets_frame(int f) {
    core::Frame frame;
    frame.frame = f;
    for (size_t j = 0; j < 2; ++j)
        for (size_t i = 0; i < kPerJet; ++i) {
            const uint64_t k = j * kPerJet + i;
            const double sign = j == 0 ? 1.0 : -1.0;
            const glm::dvec3 v(sign * 2.0 + 0.3 * (test::hash01(11, k) - 0.5),
                               0.3 * (test::hash01(12, k) - 0.5), 0.3 * (test::hash01(13, k) - 0.5));
            const glm::dvec3 x0(1.0 + 4.0 * test::hash01(14, k), test::hash01(15, k),
                                test::hash01(16, k));
            frame.positions.push_back(glm::vec3(x0 + v * (double(f) / kFps)));
            frame.velocities.push_back(glm::vec3(v));
        }
    return frame;
}

core::ClusterParams jet_params(bool with_spread) {
    core::ClusterParams p;
    p.radius = 0.3;
    p.tolerance = 0.3;
    p.max_velocity = 4.0;
    if (with_spread) p.max_velocity_spread = 1.0;
    return p;
}

/// Per cluster (by label) the member indices of one frame.
std::map<int, std::vector<uint32_t>> members_by_label(const std::vector<int32_t>& labels) {
    std::map<int, std::vector<uint32_t>> out;
    for (size_t i = 0; i < labels.size(); ++i)
        if (labels[i] >= 0) out[labels[i]].push_back(uint32_t(i));
    return out;
}

/// The share of a member list's points from its majority jet.
double majority_share(const std::vector<uint32_t>& members) {
    size_t first = 0;
    for (uint32_t p : members) first += p < kPerJet;
    return double(std::max(first, members.size() - first)) / double(members.size());
}

/// Largest distance from the mean to a member of `values[members]`.
double spread_of(const std::vector<glm::vec3>& values, const std::vector<uint32_t>& members) {
    glm::dvec3 mean(0.0);
    for (uint32_t p : members) mean += glm::dvec3(values[p]);
    mean /= double(members.size());
    double r = 0.0;
    for (uint32_t p : members) r = std::max(r, glm::length(glm::dvec3(values[p]) - mean));
    return r;
}

struct JetRun {
    size_t samples = 0, pure = 0, mixed = 0;  // pure: >= 99% one jet; mixed: < 90%
    double worst_share = 1.0;
    double largest_radius = 0.0, largest_spread = 0.0;
    std::vector<std::vector<int32_t>> labels;
    core::Tracks tracks;
};

JetRun run_jets(bool with_spread) {
    const core::ClusterParams params = jet_params(with_spread);
    core::SpaceTimeClustering st(params, kFps);
    JetRun run;
    for (int f = 1; f <= kFrames; ++f) {
        const core::Frame frame = jets_frame(f);
        run.labels.push_back(st.add_frame(frame, {}, core::FeatureTable{}));
        for (const auto& [id, members] : members_by_label(run.labels.back())) {
            const double share = majority_share(members);
            ++run.samples;
            run.pure += share >= 0.99;
            run.mixed += share < 0.9;
            run.worst_share = std::min(run.worst_share, share);
            run.largest_radius = std::max(run.largest_radius, spread_of(frame.positions, members));
            run.largest_spread = std::max(run.largest_spread, spread_of(frame.velocities, members));
        }
    }
    run.tracks = st.finish();
    return run;
}

TEST(VelocityClustering, SpreadBoundSeparatesInterpenetratingJets) {
    const JetRun with = run_jets(true);
    const JetRun without = run_jets(false);
    ASSERT_GT(with.samples, 100u);
    ASSERT_GT(without.samples, 100u);
    // With the bound every cluster of every frame holds >= 99% points of one jet.
    EXPECT_EQ(with.pure, with.samples) << "worst majority share " << with.worst_share;
    // Without it most clusters mix the jets (more than 10% from the other one).
    EXPECT_GT(double(without.mixed), 0.5 * double(without.samples))
        << without.mixed << " of " << without.samples;
    std::printf("jets: with the bound %zu/%zu samples pure (worst share %.4f); without it "
                "%zu/%zu mixed, %zu pure\n",
                with.pure, with.samples, with.worst_share, without.mixed, without.samples,
                without.pure);
}

TEST(VelocityClustering, RadiusAndSpreadBoundsHoldOnEverySample) {
    const JetRun with = run_jets(true);
    const core::ClusterParams p = jet_params(true);
    // Recomputed from the labels and the input velocities, not from the samples.
    EXPECT_LE(with.largest_radius, p.max_radius() * (1.0 + 1e-6));
    EXPECT_LE(with.largest_spread, *p.max_velocity_spread * (1.0 + 1e-6));
    for (const core::ClusterTrack& t : with.tracks.clusters)
        for (const core::ClusterSample& s : t.samples) {
            EXPECT_GE(double(s.radius), p.min_radius() * (1.0 - 1e-6)) << "cluster " << t.id;
            EXPECT_LE(double(s.radius), p.max_radius() * (1.0 + 1e-6)) << "cluster " << t.id;
        }
    // The bound is what makes the jets separate: without it the spread is far larger.
    EXPECT_GT(run_jets(false).largest_spread, 1.5);
}

TEST(VelocityClustering, SpatialClustersRespectTheSpreadBound) {
    const core::Frame frame = jets_frame(1);
    std::vector<uint32_t> all(frame.size());
    std::iota(all.begin(), all.end(), 0u);
    const core::ClusterParams p = jet_params(true);
    for (size_t tile : {core::kSpatialTilePoints, size_t(700)}) {
        const core::PointClusters c = core::cluster_spatially(frame.positions, frame.velocities,
                                                              all, p, tile);
        ASSERT_GT(c.size(), 20u);
        for (size_t k = 0; k < c.size(); ++k) {
            const std::vector<uint32_t> m(c.begin(k), c.end(k));
            EXPECT_GE(majority_share(m), 0.99) << "cluster " << k << " tile " << tile;
            EXPECT_LE(spread_of(frame.velocities, m), *p.max_velocity_spread * (1.0 + 1e-9));
            const double r = spread_of(frame.positions, m);
            EXPECT_LE(r, p.max_radius() * (1.0 + 1e-9));
            EXPECT_GE(r, p.min_radius() * (1.0 - 1e-9));
        }
    }
}

TEST(VelocityClustering, SameResultForOneAndTwoThreads) {
    std::vector<std::vector<int32_t>> one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = run_jets(true).labels;
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = run_jets(true).labels;
    }
    EXPECT_EQ(one, two);
}

TEST(VelocityClustering, TheBoundIsValidatedAndKeptInTracks) {
    for (double bad : {0.0, -1.0, double(NAN), double(INFINITY)}) {
        core::ClusterParams p = jet_params(true);
        p.max_velocity_spread = bad;
        try {
            core::validate_cluster_params(p, "scene.json:/layers/0/cluster");
            ADD_FAILURE() << bad << " accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(
                          "scene.json:/layers/0/cluster: max velocity spread must be > 0"),
                      std::string::npos)
                << e.what();
        }
    }
    core::Tracks tracks;
    tracks.params = jet_params(true);
    const core::Tracks back = core::parse_tracks(core::encode_tracks(tracks), "t.json");
    ASSERT_TRUE(back.params.max_velocity_spread.has_value());
    EXPECT_EQ(*back.params.max_velocity_spread, 1.0);
    tracks.params.max_velocity_spread.reset();
    const std::string plain = core::encode_tracks(tracks);
    EXPECT_EQ(plain.find("max_velocity_spread"), std::string::npos);
    EXPECT_FALSE(core::parse_tracks(plain, "t.json").params.max_velocity_spread.has_value());
}

}  // namespace
}  // namespace mstamp
