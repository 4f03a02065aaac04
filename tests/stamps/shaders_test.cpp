// The shipped motion shaders on hand-made tracks: clips, clip times, transforms, headings,
// split alignment, and identical results for any thread count.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtx/quaternion.hpp>
#include <tbb/global_control.h>

#include "stamps/stamp_engine.h"
#include "stamps/stamps_io.h"
#include "tests/stamps/stamps_test_util.h"

namespace mstamp {
namespace {

using stamps::StampInstance;
using stamps::StampSet;

StampSet run(const stamps::ShaderSource& shader, const core::Tracks& tracks,
             const stamps::BrushCatalog& brushes, const std::string& layer = "test",
             std::vector<stamps::ShaderParam> params = {}) {
    return stamps::evaluate_stamps({stamps::ShaderLayer{layer, shader, &tracks, &brushes, {}, std::move(params)}});
}

// The brush, clip or layer name of a stamp field.
std::string name(const StampSet& set, stamps::NameId id) { return set.name(id); }

const StampInstance* find(const StampSet& set, int frame, int cluster) {
    for (const stamps::StampFrame& f : set.frames)
        if (f.frame == frame)
            for (const StampInstance& s : set.stamps_of(f))
                if (s.cluster == cluster) return &s;
    return nullptr;
}

glm::vec3 forward_of(const StampInstance& s) { return glm::rotate(s.orientation, glm::vec3(0, 0, 1)); }
glm::vec3 up_of(const StampInstance& s) { return glm::rotate(s.orientation, glm::vec3(0, 1, 0)); }

void expect_near(glm::vec3 a, glm::vec3 b, float tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(ButterflyShader, LandsIdlesThenHoldsAndTakesOffWithoutPopping) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 120);
    const glm::vec3 normal = glm::normalize(glm::vec3(0, 1, 1));
    tracks.clusters.push_back(test::make_track(
        7, 30, 80, 0.1f, [](int f) { return glm::vec3(0.01f * float(f), 1.0f, 0.0f); },
        [](int) { return glm::vec3(0.24f, 0, 0); }, normal));
    const StampSet set = run(test::shipped_shader("butterfly.lua"), tracks, brushes);

    // spawn lasts 0.5 s = 12 frames at 24 fps (the head: landing); takeoff 0.75 s = 18 (the tail).
    EXPECT_EQ(find(set, 17, 7), nullptr);
    const StampInstance* arrives = find(set, 18, 7);
    ASSERT_NE(arrives, nullptr);
    EXPECT_EQ(name(set, arrives->brush), "butterfly");
    EXPECT_EQ(name(set, arrives->clip), "spawn");
    EXPECT_DOUBLE_EQ(arrives->clip_time, 0.0);
    EXPECT_LT(arrives->opacity, 0.1f);  // fades in: no pop
    // It comes down along the surface normal onto the patch.
    EXPECT_GT(glm::dot(arrives->position - glm::vec3(0.3f, 1.0f, 0.0f), normal), 0.2f);
    for (int f = 19; f <= 30; ++f) {
        const StampInstance* a = find(set, f - 1, 7);
        const StampInstance* b = find(set, f, 7);
        EXPECT_GE(b->opacity, a->opacity) << f;
        EXPECT_LT(glm::dot(b->position - glm::vec3(0.3f, 1.0f, 0.0f), normal),
                  glm::dot(a->position - glm::vec3(0.3f, 1.0f, 0.0f), normal) + 1e-6f)
            << f;
    }
    EXPECT_NEAR(find(set, 29, 7)->clip_time, 11.0 / 24.0, 1e-12);
    const StampInstance* landed = find(set, 30, 7);
    EXPECT_EQ(name(set, landed->clip), "idle");
    EXPECT_NEAR(landed->clip_time, 0.0, 1e-12);
    EXPECT_EQ(landed->opacity, 1.0f);
    expect_near(landed->position, glm::vec3(0.30f, 1.0f, 0.0f), 1e-6f);

    const StampInstance* mid = find(set, 48, 7);  // 18 frames into idle (1 s loop)
    ASSERT_NE(mid, nullptr);
    EXPECT_EQ(name(set, mid->clip), "idle");
    EXPECT_NEAR(mid->clip_time, 18.0 / 24.0, 1e-12);
    EXPECT_NEAR(find(set, 58, 7)->clip_time, 4.0 / 24.0, 1e-12);      // wrapped: 28 frames → 4
    expect_near(mid->position, glm::vec3(0.48f, 1.0f, 0.0f), 1e-6f);  // rides its patch
    expect_near(mid->scale, glm::vec3(0.2f), 1e-6f);  // radius 0.1 / brush radius 0.5
    expect_near(up_of(*mid), normal, 1e-5f);          // sits on the surface

    const StampInstance* death = find(set, 80, 7);
    ASSERT_NE(death, nullptr);
    EXPECT_EQ(name(set, death->clip), "idle");
    for (int f = 81; f <= 98; ++f) {
        const StampInstance* s = find(set, f, 7);
        ASSERT_NE(s, nullptr) << "frame " << f;
        EXPECT_EQ(name(set, s->clip), "takeoff");
        EXPECT_NEAR(s->clip_time, double(f - 81) / 24.0, 1e-12) << "frame " << f;
        EXPECT_EQ(s->position, death->position) << "frame " << f;
        EXPECT_EQ(s->orientation, death->orientation) << "frame " << f;
        EXPECT_EQ(s->scale, death->scale) << "frame " << f;
        EXPECT_LE(s->opacity, find(set, f - 1, 7)->opacity) << "frame " << f;
    }
    EXPECT_EQ(find(set, 81, 7)->opacity, 1.0f);
    EXPECT_LT(find(set, 98, 7)->opacity, 0.1f);  // fades out as it flies away: no pop
    EXPECT_EQ(find(set, 99, 7), nullptr);        // the tail ends with the clip
    EXPECT_EQ(set.frames.front().frame, 1);
    EXPECT_EQ(set.frames.back().frame, 120);
}

TEST(ButterflyShader, TakesOffWhenItsClusterStartsFadingNotWhenItDies) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 120);
    core::ClusterTrack t = test::make_track(
        3, 10, 60, 0.1f, [](int) { return glm::vec3(0.0f, 1.0f, 0.0f); },
        [](int) { return glm::vec3(0); });
    // A dip in grace that recovers (30-31), then the grace run it ends in (55-60).
    for (core::ClusterSample& s : t.samples)
        if ((s.frame >= 30 && s.frame <= 31) || s.frame >= 55) {
            s.grace = true;
            s.count = 2;
            s.radius = 0.01f;
        }
    tracks.clusters.push_back(t);
    const StampSet set = run(test::shipped_shader("butterfly.lua"), tracks, brushes);
    for (int f = 28; f <= 54; ++f) {
        EXPECT_EQ(name(set, find(set, f, 3)->clip), "idle") << f;
        expect_near(find(set, f, 3)->scale, glm::vec3(0.2f), 1e-6f);  // the dip does not shrink it
    }
    for (int f = 55; f <= 72; ++f) {
        EXPECT_EQ(name(set, find(set, f, 3)->clip), "takeoff") << f;
        EXPECT_NEAR(find(set, f, 3)->clip_time, double(f - 55) / 24.0, 1e-12);
    }
    // The take-off cross-fades from the idle pose of frame 54 over 0.2 s.
    EXPECT_EQ(name(set, find(set, 55, 3)->blend_clip), "idle");
    EXPECT_DOUBLE_EQ(find(set, 55, 3)->blend_clip_time, find(set, 54, 3)->clip_time);
    EXPECT_EQ(find(set, 55, 3)->blend_weight, 0.0f);
    EXPECT_FLOAT_EQ(find(set, 57, 3)->blend_weight, float(2.0 / 24.0 / 0.2));
    EXPECT_EQ(find(set, 60, 3)->blend_clip, 0u);
    EXPECT_EQ(find(set, 73, 3), nullptr);  // flown away
}

TEST(FishShader, HeadingFollowsVelocityWithLimitedTurnRate) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 80);
    // Swims along +X until frame 20, then along +Z.
    auto velocity = [](int f) { return f < 20 ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1); };
    tracks.clusters.push_back(test::make_track(
        0, 1, 80, 0.05f, [](int f) { return glm::vec3(float(f) / 24.0f, 0, 0); }, velocity));
    const StampSet set = run(test::shipped_shader("fish.lua"), tracks, brushes);

    for (int f = 1; f < 20; ++f) expect_near(forward_of(*find(set, f, 0)), glm::vec3(1, 0, 0), 1e-5f);
    // fish.lua turns at most 3 rad/s: 0.125 rad per frame, so a quarter turn takes 13 frames.
    const float step = 3.0f / 24.0f;
    for (int f = 20; f <= 80; ++f) {
        const glm::vec3 a = forward_of(*find(set, f - 1, 0)), b = forward_of(*find(set, f, 0));
        EXPECT_LE(std::acos(std::min(1.0f, glm::dot(a, b))), step + 1e-3f) << "frame " << f;
        EXPECT_NEAR(up_of(*find(set, f, 0)).y, 1.0f, 1e-5f);  // stays level
    }
    EXPECT_GT(glm::dot(forward_of(*find(set, 26, 0)), glm::vec3(0, 0, 1)), 0.5f);
    expect_near(forward_of(*find(set, 33, 0)), glm::vec3(0, 0, 1), 1e-5f);
    expect_near(find(set, 40, 0)->scale, glm::vec3(0.2f), 1e-6f);  // 0.05 / 0.25
    EXPECT_EQ(name(set, find(set, 40, 0)->clip), "swim");
}

TEST(FishShader, SwimSpeedFollowsClusterSpeed) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 30);
    // fish.lua: swim rate = clamp(speed / body length × 0.5 × clip seconds, 0.5, 3), body = 2 radius.
    const float speeds[] = {0.1f, 0.2f, 0.4f, 100.0f};  // rates 0.5, 1, 2, then clamped to 3 (float data)
    for (int c = 0; c < 4; ++c) {
        const float v = speeds[c];
        tracks.clusters.push_back(test::make_track(
            c, 1, 30, 0.05f, [=](int f) { return glm::vec3(v * float(f) / 24.0f, float(c), 0); },
            [=](int) { return glm::vec3(v, 0, 0); }));
    }
    const StampSet set = run(test::shipped_shader("fish.lua"), tracks, brushes);
    const double rates[] = {0.5, 1.0, 2.0, 3.0};
    for (int c = 0; c < 4; ++c)
        for (int f = 2; f <= 30; ++f) {
            double step = find(set, f, c)->clip_time - find(set, f - 1, c)->clip_time;
            if (step < 0) step += 1.0;  // the 1 s swim clip loops
            EXPECT_NEAR(step, rates[c] / 24.0, 1e-6) << "cluster " << c << " frame " << f;
        }
}

TEST(FishShader, SplitChildStartsAlignedWithParent) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 60);
    tracks.clusters.push_back(test::make_track(
        0, 1, 60, 0.05f, [](int f) { return glm::vec3(0, 0, float(f) / 24.0f); },
        [](int) { return glm::vec3(0, 0, 1); }));
    core::ClusterTrack child = test::make_track(
        1, 20, 60, 0.05f, [](int f) { return glm::vec3(float(f - 20) / 24.0f, 0, 20.0f / 24.0f); },
        [](int) { return glm::vec3(1, 0, 0); });
    child.split_from = 0;
    tracks.clusters.push_back(child);
    // Without schooling, so the parent keeps its own heading (schooling is tested below).
    const StampSet set = run(test::shipped_shader("fish.lua"), tracks, brushes, "test", {{"schooling", false}});

    // For its first 6 frames the child swims along its parent's heading (+Z), not its own.
    for (int f = 20; f < 26; ++f) {
        expect_near(forward_of(*find(set, f, 1)), forward_of(*find(set, f, 0)), 1e-5f);
        expect_near(forward_of(*find(set, f, 1)), glm::vec3(0, 0, 1), 1e-5f);
    }
    // Then it turns towards its own velocity at the limited rate.
    EXPECT_LT(forward_of(*find(set, 26, 1)).x, 0.2f);
    expect_near(forward_of(*find(set, 45, 1)), glm::vec3(1, 0, 0), 1e-5f);
}

TEST(FishShader, GrowsInBeforeBirthShrinksAfterDeathAndMergesIntoItsReceiver) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 60);
    auto along_x = [](int f) { return glm::vec3(float(f) / 24.0f, 0, 0); };
    tracks.clusters.push_back(
        test::make_track(0, 20, 40, 0.05f, along_x, [](int) { return glm::vec3(1, 0, 0); }));
    core::ClusterTrack receiver = test::make_track(
        1, 1, 60, 0.05f, [](int f) { return glm::vec3(float(f) / 24.0f, 1.0f, 0); },
        [](int) { return glm::vec3(1, 0, 0); });
    tracks.clusters.push_back(receiver);
    tracks.clusters[0].merge_into = 1;
    const StampSet set = run(test::shipped_shader("fish.lua"), tracks, brushes);

    // Grows in over the 4 frames before birth, along its path, at full opacity.
    EXPECT_EQ(find(set, 15, 0), nullptr);
    float last = 0.0f;
    for (int f = 16; f <= 20; ++f) {
        const StampInstance* s = find(set, f, 0);
        ASSERT_NE(s, nullptr) << f;
        EXPECT_GT(s->scale.x, last) << f;
        last = s->scale.x;
        expect_near(s->position, along_x(f), 1e-5f);  // swimming in, not standing still
    }
    EXPECT_LT(find(set, 16, 0)->scale.x, 0.5f * 0.2f);  // appears below half its size: no pop
    expect_near(find(set, 20, 0)->scale, glm::vec3(0.2f), 1e-6f);  // radius 0.05 / 0.25
    // After death it swims into the receiver as it shrinks away over 6 frames.
    for (int f = 41; f <= 46; ++f) {
        const StampInstance* s = find(set, f, 0);
        ASSERT_NE(s, nullptr) << f;
        EXPECT_LT(s->scale.x, find(set, f - 1, 0)->scale.x) << f;
        EXPECT_GT(s->position.y, find(set, f - 1, 0)->position.y) << f;  // towards y = 1
    }
    EXPECT_LT(find(set, 46, 0)->scale.x, 0.5f * 0.2f);
    EXPECT_GT(find(set, 46, 0)->position.y, 0.9f);
    EXPECT_EQ(find(set, 47, 0), nullptr);
}

TEST(FishShader, ASplitChildStartsOnItsParentAndFadesIn) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 60);
    tracks.clusters.push_back(test::make_track(
        0, 1, 60, 0.08f, [](int f) { return glm::vec3(0, 0, float(f) / 24.0f); },
        [](int) { return glm::vec3(0, 0, 1); }));
    core::ClusterTrack child = test::make_track(
        1, 20, 60, 0.05f,
        [](int f) { return glm::vec3(float(f - 20) / 24.0f + 0.2f, 0, float(f) / 24.0f); },
        [](int) { return glm::vec3(1, 0, 1); });
    child.split_from = 0;
    tracks.clusters.push_back(child);
    const StampSet set = run(test::shipped_shader("fish.lua"), tracks, brushes);
    for (int f = 16; f <= 20; ++f) {
        const StampInstance* c = find(set, f, 1);
        ASSERT_NE(c, nullptr) << f;
        expect_near(c->position, find(set, f, 0)->position, 1e-5f);  // on its parent
        expect_near(c->scale, find(set, f, 0)->scale, 1e-6f);        // at its size
        if (f > 16) {
            EXPECT_GT(c->opacity, find(set, f - 1, 1)->opacity) << f;
        }
    }
    EXPECT_LT(find(set, 16, 1)->opacity, 0.2f);  // fades in: no pop
    EXPECT_EQ(find(set, 20, 1)->opacity, 1.0f);
    // Then separates over 6 frames, to its own place and size.
    EXPECT_GT(glm::distance(find(set, 23, 1)->position, find(set, 23, 0)->position), 0.01f);
    expect_near(find(set, 30, 1)->position, glm::vec3(10.0f / 24.0f + 0.2f, 0, 30.0f / 24.0f),
                1e-5f);
    expect_near(find(set, 30, 1)->scale, glm::vec3(0.2f), 1e-6f);
}

TEST(FishShader, SchoolingKeepsNeighboursApartAndAlignsThem) {
    // Three clusters swimming side by side closer than the sum of their radii (0.1 each,
    // 0.12 apart), the middle one heading a little off the others.
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 40);
    for (int id = 0; id < 3; ++id)
        tracks.clusters.push_back(test::make_track(
            id, 1, 40, 0.1f, [=](int f) { return glm::vec3(float(f) / 24.0f, 0.0f, 0.12f * float(id)); },
            [=](int) { return id == 1 ? glm::normalize(glm::vec3(1, 0, 0.4f)) : glm::vec3(1, 0, 0); }));
    // The fish's bounding radius is its scale times the brush radius (0.25).
    auto gap = [](const StampInstance& a, const StampInstance& b) {
        return glm::distance(a.position, b.position) - 0.25f * (a.scale.x + b.scale.x);
    };
    const StampSet apart = run(test::shipped_shader("fish.lua"), tracks, brushes);
    const StampSet together = run(test::shipped_shader("fish.lua"), tracks, brushes, "test", {{"schooling", false}});
    // From RAMP (4) frames after birth to RAMP frames before the end the pairs are established.
    for (int f = 5; f <= 36; ++f) {
        for (int a = 0; a < 2; ++a) {
            // Without schooling neighbours overlap by 0.08; with it they clear each other.
            EXPECT_NEAR(gap(*find(together, f, a), *find(together, f, a + 1)), -0.08f, 1e-4f) << f;
            EXPECT_GT(gap(*find(apart, f, a), *find(apart, f, a + 1)), -1e-3f) << f;
            EXPECT_GT(glm::distance(find(apart, f, a)->position, find(apart, f, a + 1)->position),
                      glm::distance(find(together, f, a)->position, find(together, f, a + 1)->position));
        }
        // The middle fish turns part of the way towards its neighbours' heading (+X).
        EXPECT_LT(forward_of(*find(apart, f, 1)).z, forward_of(*find(together, f, 1)).z - 0.05f) << f;
    }
}

TEST(BirdShader, FlapsWhileRisingGlidesWhileFalling) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 40);
    tracks.clusters.push_back(test::make_track(
        0, 1, 40, 0.1f, [](int f) { return glm::vec3(float(f), 0, 0); },
        [](int f) { return f <= 20 ? glm::vec3(1, 0.5f, 0) : glm::vec3(1, -0.5f, 0); }));
    const StampSet set = run(test::shipped_shader("bird.lua"), tracks, brushes);
    EXPECT_EQ(name(set, find(set, 5, 0)->clip), "flap");
    EXPECT_EQ(name(set, find(set, 30, 0)->clip), "glide");
    EXPECT_NEAR(find(set, 30, 0)->clip_time, 29.0 / 24.0, 1e-9);  // glide loops from birth, 2 s
    expect_near(forward_of(*find(set, 30, 0)), glm::normalize(glm::vec3(1, -0.5f, 0)), 1e-5f);
}

double param(const StampSet& set, const StampInstance& s, const std::string& key) {
    for (const stamps::StampParam& p : set.params_of(s))
        if (set.name(p.name) == key) return p.value;
    ADD_FAILURE() << "no param " << key;
    return 0.0;
}

TEST(SpringShader, StretchBendAndRevolutionFromClusterMotion) {
    // Speed 20 radii per second, half-way from no stretch (4) to full (36): stretch 2 + 0.5,
    // held on the palette's 3/16 steps (2.4375); bend = curvature × radius × 0.5 = 0.2 → 0.1875.
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 30);
    core::ClusterTrack t = test::make_track(
        0, 1, 30, 0.2f, [](int f) { return glm::vec3(0, 4.0f * float(f) / 24.0f, 0); },
        [](int) { return glm::vec3(0, 4.0f, 0); });
    for (core::ClusterSample& s : t.samples) s.trajectory_curvature = 2.0f;
    tracks.clusters.push_back(t);
    const StampSet set = run(test::shipped_shader("spring.lua"), tracks, brushes);
    const StampInstance* s = find(set, 13, 0);
    ASSERT_NE(s, nullptr);
    const auto params = set.params_of(*s);
    ASSERT_EQ(params.size(), 3u);
    EXPECT_DOUBLE_EQ(param(set, *s, "stretch"), 13 * 3.0 / 16.0);
    EXPECT_DOUBLE_EQ(param(set, *s, "bend"), 3.0 / 16.0);
    expect_near(up_of(*s), glm::vec3(0, 1, 0), 1e-5f);  // axis along the motion
    // The revolution: age in seconds × 1.5 rad/s in steps of π/4 (12 frames: 0.75 rad → π/4),
    // the orientation's turn about the axis, with bend_axis turning the bend back by as much.
    EXPECT_NEAR(param(set, *s, "bend_axis"), -M_PI / 4, 1e-12);
    for (int f = 1; f <= 30; ++f) {
        const StampInstance& g = *find(set, f, 0);
        const double rev = std::floor((f - 1) / 24.0 * 1.5 / (M_PI / 4) + 0.5) * (M_PI / 4);
        const double a = param(set, g, "bend_axis");
        EXPECT_NEAR(std::remainder(a + rev, 2 * M_PI), 0.0, 1e-9) << f;
        // Every shape is one of the palette's: a handful of posed meshes for the whole layer.
        EXPECT_DOUBLE_EQ(std::fmod(param(set, g, "stretch") * 16.0, 3.0), 0.0) << f;
    }
}

TEST(SpringShader, ShapeHoldsItsStepAgainstJitter) {
    // A speed that wobbles across a palette boundary every frame (stretch 2.53 ± 0.04, about
    // the boundary between the steps 2.4375 and 2.625): the stretch stays on one step.
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 40);
    auto speed = [](int f) { return 0.2f * (4.0f + 32.0f * (0.53f + (f % 2 ? 0.04f : -0.04f))); };
    tracks.clusters.push_back(test::make_track(
        0, 1, 40, 0.2f, [](int f) { return glm::vec3(0, float(f), 0); },
        [=](int f) { return glm::vec3(0, speed(f), 0); }));
    const StampSet set = run(test::shipped_shader("spring.lua"), tracks, brushes);
    const double first = param(set, *find(set, 1, 0), "stretch");
    for (int f = 2; f <= 40; ++f) EXPECT_EQ(param(set, *find(set, f, 0), "stretch"), first) << f;
    // A real change of speed moves it, a step at a time.
    tracks.clusters[0] = test::make_track(
        0, 1, 40, 0.2f, [](int f) { return glm::vec3(0, float(f), 0); },
        [](int f) { return glm::vec3(0, f < 20 ? 1.6f : 6.0f, 0); });
    const StampSet moved = run(test::shipped_shader("spring.lua"), tracks, brushes);
    EXPECT_DOUBLE_EQ(param(moved, *find(moved, 10, 0), "stretch"), 11 * 3.0 / 16.0);  // 8 radii/s: 2.125
    EXPECT_DOUBLE_EQ(param(moved, *find(moved, 30, 0), "stretch"), 15 * 3.0 / 16.0);  // 30 radii/s: 2.8125
}

TEST(SpringShader, BendsTowardsItsPathsCurvatureNormal) {
    // A circle of radius 2 in the XZ plane, a quarter turn per second: the curvature normal
    // points to the centre. The spring bends towards +X turned by bend_axis about its axis
    // (+Y, right-handed): that direction, in the world, must be the normal.
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 30);
    const float w = float(M_PI / 2), radius = 2.0f;
    core::ClusterTrack t = test::make_track(
        0, 1, 30, 0.8f,
        [=](int f) { return radius * glm::vec3(std::cos(w * float(f) / 24.0f), 0, std::sin(w * float(f) / 24.0f)); },
        [=](int f) { return radius * w * glm::vec3(-std::sin(w * float(f) / 24.0f), 0, std::cos(w * float(f) / 24.0f)); });
    for (core::ClusterSample& s : t.samples) s.trajectory_curvature = 1.0f / radius;
    tracks.clusters.push_back(t);
    const StampSet set = run(test::shipped_shader("spring.lua"), tracks, brushes);
    for (int f = 3; f <= 28; ++f) {
        const StampInstance& s = *find(set, f, 0);
        const float a = float(param(set, s, "bend_axis"));
        const glm::vec3 bend_dir = glm::rotate(s.orientation, glm::vec3(std::cos(a), 0, -std::sin(a)));
        const float th = w * float(f) / 24.0f;
        EXPECT_GT(glm::dot(bend_dir, glm::vec3(-std::cos(th), 0, -std::sin(th))), 0.99f) << f;
        EXPECT_DOUBLE_EQ(param(set, s, "bend"), 3.0 / 16.0) << f;  // 0.5 × 0.8 × 0.5 = 0.2
    }
}

TEST(FishShader, BendsIntoItsTurns) {
    // Along +X, then a turn towards +Z from frame 20: the inside of the turn is +Z, which is
    // heading × up, the direction bend_axis π/2 bends towards, so the bend is positive.
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 80);
    auto velocity = [](int f) { return f < 20 ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1); };
    tracks.clusters.push_back(test::make_track(
        0, 1, 80, 0.05f, [](int f) { return glm::vec3(float(f) / 24.0f, 0, 0); }, velocity));
    const StampSet set = run(test::shipped_shader("fish.lua"), tracks, brushes, "test", {{"schooling", false}});
    for (int f = 1; f < 20; ++f) EXPECT_EQ(param(set, *find(set, f, 0), "bend"), 0.0) << f;
    for (int f = 21; f <= 32; ++f) {
        EXPECT_GT(param(set, *find(set, f, 0), "bend"), 0.3) << f;
        EXPECT_LE(param(set, *find(set, f, 0), "bend"), 0.8) << f;
        EXPECT_NEAR(param(set, *find(set, f, 0), "bend_axis"), M_PI / 2, 1e-12);
    }
    EXPECT_LT(param(set, *find(set, 45, 0), "bend"), 0.01);  // straight again: eased back
}

TEST(BirdShader, StretchesWithSpeed) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 40);
    tracks.clusters.push_back(test::make_track(
        0, 1, 40, 0.1f, [](int f) { return glm::vec3(float(f), 0, 0); },
        [](int f) { return f <= 20 ? glm::vec3(0.2f, 0.1f, 0) : glm::vec3(0.4f, -0.1f, 0); }));
    const StampSet set = run(test::shipped_shader("bird.lua"), tracks, brushes);
    // 1 + 0.1 × speed / radius (radius 0.1), at most 1.4.
    EXPECT_NEAR(param(set, *find(set, 10, 0), "stretch"), 1.0 + 0.1 * std::sqrt(0.05) / 0.1, 1e-6);
    EXPECT_NEAR(param(set, *find(set, 30, 0), "stretch"), 1.4, 1e-12);
    // A cut between clips (birds do not blend).
    EXPECT_EQ(name(set, find(set, 21, 0)->clip), "glide");
    EXPECT_EQ(find(set, 21, 0)->blend_clip, 0u);
}

core::Tracks many_tracks(int clusters, int frames) {
    core::Tracks tracks = test::make_tracks(1, frames);
    for (int c = 0; c < clusters; ++c) {
        const int birth = 1 + (c * 7) % (frames / 2), death = std::min(frames, birth + 10 + (c * 13) % frames);
        const float phase = float(c) * 0.37f;
        core::ClusterTrack t = test::make_track(
            c, birth, death, 0.05f + 0.001f * float(c % 10),
            [=](int f) { return glm::vec3(std::cos(phase + 0.1f * float(f)), 0.01f * float(f), std::sin(phase + 0.1f * float(f))); },
            [=](int f) { return glm::vec3(-std::sin(phase + 0.1f * float(f)), 0.01f, std::cos(phase + 0.1f * float(f))) * 2.4f; });
        if (c > 0 && c % 5 == 0) t.split_from = c - 1;
        if (c % 7 == 0 && c + 1 < clusters) t.merge_into = c + 1;
        tracks.clusters.push_back(t);
    }
    return tracks;
}

TEST(StampEngine, IdenticalResultsForOneAndTwoThreads) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    const core::Tracks tracks = many_tracks(300, 60);
    for (const char* shader : {"fish.lua", "butterfly.lua", "bird.lua", "spring.lua"}) {
        std::string bytes[2];
        StampSet sets[2];
        for (int threads = 1; threads <= 2; ++threads) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
            sets[threads - 1] = run(test::shipped_shader(shader), tracks, brushes);
            bytes[threads - 1] = stamps::encode_stamps(sets[threads - 1]);
        }
        EXPECT_GT(sets[0].instance_count(), 3000u) << shader;
        EXPECT_TRUE(sets[0] == sets[1]) << shader;
        EXPECT_EQ(bytes[0], bytes[1]) << shader;
    }
}

TEST(StampEngine, LayersGetDistinctStampIdsInOrder) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    const core::Tracks a = many_tracks(4, 30), b = many_tracks(3, 30);
    const StampSet set = stamps::evaluate_stamps(
        {stamps::ShaderLayer{"fish", test::shipped_shader("fish.lua"), &a, &brushes, {}},
         stamps::ShaderLayer{"birds", test::shipped_shader("bird.lua"), &b, &brushes, {}}});
    for (const stamps::StampFrame& f : set.frames) {
        int last = -1;
        for (const StampInstance& s : set.stamps_of(f)) {
            EXPECT_GT(s.id, last);  // layer, then cluster order
            last = s.id;
            const bool fish = set.name(s.layer) == "fish";
            EXPECT_EQ(s.id, fish ? s.cluster : 4 + s.cluster);
            EXPECT_EQ(set.name(s.brush), fish ? "fish" : "bird");
        }
    }
}

}  // namespace
}  // namespace mstamp
