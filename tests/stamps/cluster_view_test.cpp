// The cluster view and the stamp fields as shaders see them: head/tail as functions,
// at() clamping, split/merge views, event counters, features; hold, visible, scale forms.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <map>

#include "stamps/stamp_engine.h"
#include "tests/stamps/stamps_test_util.h"

namespace mstamp {
namespace {

// Cluster 0 lives 5..10 and merges into 1; cluster 1 lives 3..20; cluster 2 splits from 1 at 12.
core::Tracks three_clusters() {
    core::Tracks tracks = test::make_tracks(1, 30);
    tracks.feature_names = {"curvature", "P.y"};
    for (auto [id_, birth, death] : {std::tuple{0, 5, 10}, std::tuple{1, 3, 20}, std::tuple{2, 12, 25}}) {
        const int id = id_;  // (clang 14 cannot capture a structured binding)
        core::ClusterTrack t = test::make_track(
            id, birth, death, 0.1f * float(id + 1), [=](int f) { return glm::vec3(float(id), float(f), 0); },
            [](int) { return glm::vec3(0, 24, 0); });
        for (core::ClusterSample& s : t.samples) s.features = {float(s.frame) * 0.5f, float(id)};
        tracks.clusters.push_back(t);
    }
    tracks.clusters[0].merge_into = 1;
    tracks.clusters[2].split_from = 1;
    return tracks;
}

using Results = std::map<std::pair<int, int>, std::map<std::string, double>>;

// Runs a shader whose params are the values to check, per (cluster, frame).
Results run(const std::string& text, const core::Tracks& tracks = three_clusters()) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    const stamps::StampSet set =
        stamps::evaluate_stamps({stamps::ShaderLayer{"v", {"v.lua", text}, &tracks, &brushes, {}}});
    Results out;
    for (const stamps::StampFrame& f : set.frames)
        for (const stamps::StampInstance& s : set.stamps_of(f)) {
            auto& m = out[{s.cluster, f.frame}];
            for (const stamps::StampParam& p : set.params_of(s)) m[set.name(p.name)] = p.value;
            m["opacity"] = s.opacity;
            m["scale.y"] = s.scale.y;
            m["position.y"] = s.position.y;
        }
    return out;
}

// The value `key` of cluster c at frame f (NaN when absent), and whether it has a stamp.
double at(Results& r, int c, int f, const char* key) {
    auto it = r.find({c, f});
    if (it == r.end() || !it->second.count(key)) return std::nan("");
    return it->second[key];
}
bool has(const Results& r, int c, int f) { return r.count({c, f}) > 0; }

TEST(ClusterView, HeadTailFunctionsAndEventCounters) {
    auto r = run(
        "head = function(c) return c.id + 1 end\n"
        "tail = function(c) return 2 end\n"
        "function shade(c, s)\n"
        "  s.brush = 'spring'\n"
        "  s.params = {alive = c.alive and 1 or 0, age = c.age, to_birth = c.frames_to_birth,\n"
        "              since_death = c.frames_since_death, life = c.lifetime, y = c.center.y}\n"
        "end\n");
    // Cluster 0: head 1 frame (4), life 5..10, tail 2 (11, 12).
    EXPECT_FALSE(has(r, 0, 3));
    EXPECT_EQ(at(r, 0, 4, "alive"), 0);
    EXPECT_EQ(at(r, 0, 4, "to_birth"), 1);
    EXPECT_EQ(at(r, 0, 4, "age"), -1);
    EXPECT_EQ(at(r, 0, 4, "y"), 5);  // outside the life the nearest sample is read
    EXPECT_EQ(at(r, 0, 7, "alive"), 1);
    EXPECT_EQ(at(r, 0, 7, "to_birth"), 0);
    EXPECT_EQ(at(r, 0, 7, "since_death"), 0);
    EXPECT_EQ(at(r, 0, 7, "life"), 6);
    EXPECT_EQ(at(r, 0, 12, "since_death"), 2);
    EXPECT_EQ(at(r, 0, 12, "y"), 10);
    EXPECT_FALSE(has(r, 0, 13));
    // Cluster 1: head 2 → from frame 1; cluster 2: head 3 → from 9.
    EXPECT_TRUE(has(r, 1, 1));
    EXPECT_FALSE(has(r, 2, 8));
    EXPECT_TRUE(has(r, 2, 9));
    // Tail of cluster 2 stops at the tracks' last frame? 25 + 2 = 27 <= 30: present.
    EXPECT_TRUE(has(r, 2, 27));
    EXPECT_FALSE(has(r, 2, 28));
}

TEST(ClusterView, ScreenRadiusAndDepthWithAPixelRadius) {
    const std::string shader =
        "function shade(c, s)\n"
        "  s.brush = 'spring'\n"
        "  s.params = {px = c.screen_radius or -1, depth = c.depth or -1,\n"
        "              parent_px = c.split_from and c.split_from.screen_radius or -2}\n"
        "end\n";
    // World radius: both fields are nil.
    auto plain = run(shader);
    EXPECT_EQ(at(plain, 1, 8, "px"), -1);
    EXPECT_EQ(at(plain, 1, 8, "depth"), -1);
    // Radius in pixels: each sample's values, on views of other clusters too.
    core::Tracks tracks = three_clusters();
    core::ScreenCamera cam;
    cam.image_height = 54;
    cam.poses.push_back({});
    tracks.params.screen = cam;
    for (core::ClusterTrack& t : tracks.clusters)
        for (core::ClusterSample& s : t.samples) {
            s.depth = 2.0f + float(s.frame);
            s.screen_radius = 10.0f * float(t.id + 1);
        }
    auto r = run(shader, tracks);
    EXPECT_EQ(at(r, 1, 8, "px"), 20);
    EXPECT_EQ(at(r, 1, 8, "depth"), 10);
    EXPECT_EQ(at(r, 2, 14, "parent_px"), 20);
    EXPECT_EQ(at(r, 0, 5, "depth"), 7);
    EXPECT_EQ(at(r, 0, 5, "px"), 10);
}

TEST(ClusterView, AtSplitMergeAndFeatures) {
    auto r = run(
        "function shade(c, s)\n"
        "  s.brush = 'spring'\n"
        "  local p, m = c.split_from, c.merge_into\n"
        "  s.params = {at_y = c:at(c.frame - 100).center.y, at_hi = c:at(1000).frame,\n"
        "    parent = p and p.id or -1, parent_frame = p and p.frame or -1, parent_r = p and p.radius or -1,\n"
        "    merge = m and m.id or -1, merge_alive = m and (m.alive and 1 or 0) or -1,\n"
        "    curv = c.features.curvature, py = c.features['P.y']}\n"
        "end\n");
    EXPECT_EQ(at(r, 1, 9, "at_y"), 3);    // clamped to birth
    EXPECT_EQ(at(r, 1, 9, "at_hi"), 20);  // clamped to death
    EXPECT_EQ(at(r, 2, 14, "parent"), 1);
    EXPECT_EQ(at(r, 2, 14, "parent_frame"), 14);  // the parent at the same frame
    EXPECT_NEAR(at(r, 2, 14, "parent_r"), 0.2, 1e-6);
    EXPECT_EQ(at(r, 1, 14, "parent"), -1);
    EXPECT_EQ(at(r, 0, 8, "merge"), 1);
    EXPECT_EQ(at(r, 0, 8, "merge_alive"), 1);
    EXPECT_EQ(at(r, 2, 14, "merge"), -1);
    EXPECT_EQ(at(r, 1, 8, "curv"), 4);
    EXPECT_EQ(at(r, 2, 13, "py"), 2);
}

TEST(ClusterView, CoherenceFieldsAndHelpers) {
    core::Tracks tracks = three_clusters();
    // Cluster 1 (3..20) dips in 8-9 (recovers) and ends in a grace run 17-20; counts 10, 10, ...
    for (core::ClusterSample& s : tracks.clusters[1].samples) {
        if (s.frame == 8 || s.frame == 9 || s.frame >= 17) s.grace = true;
        s.count = s.grace ? (s.frame == 9 ? 0 : 4) : 10;
        if (s.grace) s.radius = 0.01f;
    }
    auto r =
        run("head = 3\n"
            "tail = 3\n"
            "function shade(c, s)\n"
            "  s.brush = 'spring'\n"
            "  s.params = {grace = c.grace and 1 or 0, fading = c.fading and 1 or 0, fade_start = "
            "c.fade_start,\n"
            "    support = c.support, to_death = c.frames_to_death, mx = c.moving_center.y, steady "
            "= c.steady_radius,\n"
            "    presence = presence(c, 3, 3), apart = separation(c, 4), merging = merging(c, 2)}\n"
            "end\n",
            tracks);
    EXPECT_EQ(at(r, 1, 7, "grace"), 0);
    EXPECT_EQ(at(r, 1, 8, "grace"), 1);
    EXPECT_EQ(at(r, 1, 8, "fading"), 0);  // a dip it recovers from
    EXPECT_NEAR(at(r, 1, 8, "support"), 0.4, 1e-9);
    EXPECT_EQ(at(r, 1, 9, "support"), 0);
    EXPECT_EQ(at(r, 1, 10, "support"), 1);
    EXPECT_NEAR(at(r, 1, 9, "steady"), 0.2, 1e-6);  // the radius of frame 7, the last full sample
    EXPECT_EQ(at(r, 1, 16, "fading"), 0);
    for (int f = 17; f <= 20; ++f) EXPECT_EQ(at(r, 1, f, "fading"), 1) << f;
    EXPECT_EQ(at(r, 1, 21, "fading"), 0);
    EXPECT_EQ(at(r, 1, 21, "grace"), 0);  // after death: not alive
    EXPECT_EQ(at(r, 1, 5, "fade_start"), 17);
    EXPECT_EQ(at(r, 0, 5, "fade_start"), 11);  // death + 1 without a grace run
    EXPECT_EQ(at(r, 1, 15, "to_death"), 5);
    EXPECT_EQ(at(r, 1, 22, "to_death"), 0);
    // The centre continued along the velocity (24 units/s = 1 a frame) outside the life.
    EXPECT_NEAR(at(r, 1, 1, "mx"), 1.0, 1e-6);
    EXPECT_NEAR(at(r, 1, 12, "mx"), 12.0, 1e-6);
    EXPECT_NEAR(at(r, 1, 22, "mx"), 22.0, 1e-6);
    // presence: 0 → 1 over the 3 frames before birth, 1 → 0 over the 3 after death.
    EXPECT_NEAR(at(r, 0, 2, "presence"), 0.15625, 1e-9);  // smoothstep(1/4)
    EXPECT_NEAR(at(r, 0, 4, "presence"), 0.84375, 1e-9);  // smoothstep(3/4)
    EXPECT_EQ(at(r, 0, 5, "presence"), 1);
    EXPECT_EQ(at(r, 0, 10, "presence"), 1);
    EXPECT_NEAR(at(r, 0, 11, "presence"), 0.84375, 1e-9);
    EXPECT_NEAR(at(r, 0, 13, "presence"), 0.15625, 1e-9);
    // separation: cluster 2 split from 1 at 12; cluster 0 did not split.
    EXPECT_EQ(at(r, 2, 11, "apart"), 0);
    EXPECT_EQ(at(r, 2, 12, "apart"), 0);
    EXPECT_NEAR(at(r, 2, 14, "apart"), 0.5, 1e-9);
    EXPECT_EQ(at(r, 2, 16, "apart"), 1);
    EXPECT_EQ(at(r, 0, 6, "apart"), 1);
    // merging: cluster 0 merges into 1 after 10; cluster 2 does not merge.
    EXPECT_EQ(at(r, 0, 10, "merging"), 0);
    EXPECT_NEAR(at(r, 0, 11, "merging"), 0.5, 1e-9);
    EXPECT_EQ(at(r, 0, 12, "merging"), 1);
    EXPECT_EQ(at(r, 2, 26, "merging"), 0);
}

// Runs `text` over `tracks` as layer "a" beside a second layer "b" and returns layer a's results.
Results run_two_layers(const std::string& text, const core::Tracks& a, const core::Tracks& b) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    const std::string other = "function shade(c, s) s.brush = 'spring' end\n";
    const stamps::StampSet set =
        stamps::evaluate_stamps({stamps::ShaderLayer{"a", {"a.lua", text}, &a, &brushes, {}},
                                 stamps::ShaderLayer{"b", {"b.lua", other}, &b, &brushes, {}}});
    Results out;
    for (const stamps::StampFrame& f : set.frames)
        for (const stamps::StampInstance& s : set.stamps_of(f)) {
            if (set.name(s.layer) != "a") continue;
            auto& m = out[{s.cluster, f.frame}];
            for (const stamps::StampParam& p : set.params_of(s)) m[set.name(p.name)] = p.value;
        }
    return out;
}

TEST(ClusterView, NeighboursAreTheClustersAliveWithinTheRadiusNearestFirst) {
    // Layer a: clusters on the x axis at 0, 1, 1 (tie), 3 and, from frame 5, one at 0.5.
    core::Tracks a = test::make_tracks(1, 8);
    const float xs[] = {0.0f, 1.0f, -1.0f, 3.0f};
    for (int id = 0; id < 4; ++id)
        a.clusters.push_back(test::make_track(
            id, 1, 8, 0.1f, [=](int) { return glm::vec3(xs[id], 0, 0); },
            [](int) { return glm::vec3(0); }));
    a.clusters.push_back(test::make_track(
        4, 5, 8, 0.1f, [](int) { return glm::vec3(0.5f, 0, 0); },
        [](int) { return glm::vec3(0); }));
    // Layer b: one cluster at (0, 0.2, 0).
    core::Tracks b = test::make_tracks(1, 8);
    b.clusters.push_back(test::make_track(
        7, 1, 8, 0.1f, [](int) { return glm::vec3(0, 0.2f, 0); },
        [](int) { return glm::vec3(0); }));
    const std::string shader =
        "function shade(c, s)\n"
        "  s.brush = 'spring'\n"
        "  local n = c:neighbours(1.5)\n"
        "  local p = {count = #n, far = #c:neighbours(10), none = #c:neighbours(0)}\n"
        "  for i, v in ipairs(n) do p['id' .. i] = v.id; p['frame' .. i] = v.frame end\n"
        "  local o = c:neighbours_in('b', 0.5)\n"
        "  p.other = #o; p.other_id = o[1] and o[1].id or -1\n"
        "  p.same = #c:neighbours_in('a', 1.5)\n"
        "  s.params = p\n"
        "end\n";
    for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        auto r = run_two_layers(shader, a, b);
        // Cluster 0 at frame 2: 1 and 2 at distance 1 (by id), not itself, not 3 (too far).
        EXPECT_EQ(at(r, 0, 2, "count"), 2);
        EXPECT_EQ(at(r, 0, 2, "id1"), 1);
        EXPECT_EQ(at(r, 0, 2, "id2"), 2);
        EXPECT_EQ(at(r, 0, 2, "frame1"), 2);
        EXPECT_EQ(at(r, 0, 2, "far"), 3);
        EXPECT_EQ(at(r, 0, 2, "none"), 0);
        // From frame 5 cluster 4 is alive and nearest.
        EXPECT_EQ(at(r, 0, 6, "count"), 3);
        EXPECT_EQ(at(r, 0, 6, "id1"), 4);
        EXPECT_EQ(at(r, 0, 6, "far"), 4);
        // The other layer, and this layer by name (itself excluded as with neighbours()).
        EXPECT_EQ(at(r, 0, 2, "other"), 1);
        EXPECT_EQ(at(r, 0, 2, "other_id"), 7);
        EXPECT_EQ(at(r, 3, 2, "other"), 0);
        EXPECT_EQ(at(r, 0, 2, "same"), 2);
    }
}

TEST(ClusterView, NeighbourQueriesCheckTheirArguments) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    const core::Tracks tracks = three_clusters();
    for (const auto& [call, message] : std::vector<std::pair<std::string, std::string>>{
             {"c:neighbours(-1)", "radius must be a number >= 0"},
             {"c:neighbours('x')", "radius must be a number >= 0"},
             {"c:neighbours_in('fishes', 1)", "no layer named 'fishes' (the scene has: v)"},
             {"c:neighbours_in(3, 1)", "layer must be a string"}}) {
        const std::string text =
            "function shade(c, s)\n  s.brush = 'spring'\n  local n = " + call + "\nend\n";
        try {
            stamps::evaluate_stamps(
                {stamps::ShaderLayer{"v", {"v.lua", text}, &tracks, &brushes, {}}});
            ADD_FAILURE() << call << " did not fail";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("v.lua:3: "), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
        }
    }
}

TEST(StampFields, VisibleHoldScaleForms) {
    auto r = run(
        "function shade(c, s)\n"
        "  s.brush = 'spring'\n"
        "  if c.id ~= 1 then s.visible = false return end\n"
        "  if c.frame < 10 then s.scale = vec3(1, c.frame, 1) s.position = c.center\n"
        "  else s:hold() end\n"
        "  s.opacity = s.scale.y / 10\n"
        "end\n");
    EXPECT_FALSE(has(r, 0, 6));  // invisible: no stamp
    EXPECT_EQ(at(r, 1, 5, "scale.y"), 5);
    EXPECT_EQ(at(r, 1, 9, "scale.y"), 9);
    for (int f = 10; f <= 20; ++f) {
        EXPECT_EQ(at(r, 1, f, "scale.y"), 9) << f;  // held from frame 9 onwards
        EXPECT_EQ(at(r, 1, f, "position.y"), 9) << f;
        EXPECT_FLOAT_EQ(float(at(r, 1, f, "opacity")), 0.9f) << f;
    }
}

}  // namespace
}  // namespace mstamp
