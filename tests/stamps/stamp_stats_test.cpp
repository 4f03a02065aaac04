// Stamp figures: lives, pops (appearing or vanishing at full opacity and size) and clips.
#include "stamps/stamp_stats.h"

#include <gtest/gtest.h>

namespace mstamp {
namespace {

using stamps::StampInstance;

/// A set over frames 1..10 built from (frame, id, opacity, scale, clip) rows, in frame order.
struct Row {
    int frame, id;
    float opacity, scale;
    const char* clip;
};

stamps::StampSet make_set(const std::vector<Row>& rows, const char* layer = "l") {
    stamps::StampSet set;
    for (int f = 1; f <= 10; ++f) {
        stamps::StampFrame frame;
        frame.frame = f;
        frame.first = uint32_t(set.stamps.size());
        for (const Row& r : rows) {
            if (r.frame != f) continue;
            StampInstance s;
            s.id = r.id;
            s.cluster = r.id;
            s.layer = set.intern(layer);
            s.clip = set.intern(r.clip);
            s.opacity = r.opacity;
            s.scale = glm::vec3(r.scale, 0.5f * r.scale, r.scale);
            set.stamps.push_back(s);
        }
        frame.count = uint32_t(set.stamps.size()) - frame.first;
        set.frames.push_back(frame);
    }
    return set;
}

TEST(StampFigures, PopsAreSuddenAppearancesAndDisappearancesInsideTheRange) {
    std::vector<Row> rows;
    for (int f = 1; f <= 10; ++f)
        rows.push_back({f, 0, 1.0f, 1.0f, "swim"});  // whole range: no pop
    for (int f = 3; f <= 6; ++f)
        rows.push_back({f, 1, 1.0f, 1.0f, "swim"});  // pops in at 3, out at 6
    for (int f = 2; f <= 10; ++f)                    // grows in: no pop
        rows.push_back({f, 2, 1.0f, f == 2 ? 0.3f : 1.0f, "idle"});
    for (int f = 1; f <= 8; ++f)  // fades out: no pop
        rows.push_back({f, 3, f == 8 ? 0.5f : 1.0f, 1.0f, "idle"});
    for (int f : {4, 5, 8, 9}) rows.push_back({f, 4, 1.0f, 2.0f, "takeoff"});  // two runs: 4 pops
    const std::vector<stamps::StampFigures> figs = stamps::stamp_figures(make_set(rows), 1, 10);
    ASSERT_EQ(figs.size(), 1u);
    const stamps::StampFigures& f = figs[0];
    EXPECT_EQ(f.layer, "l");
    EXPECT_EQ(f.stamps, 5u);
    EXPECT_EQ(f.stamp_frames, 10u + 4u + 9u + 8u + 4u);
    EXPECT_DOUBLE_EQ(f.life_median, 8.0);  // 10, 4, 9, 8, 4
    EXPECT_EQ(f.pops_in, 3u);              // 1 at 3; 4 at 4 and 8
    EXPECT_EQ(f.pops_out, 3u);             // 1 at 6; 4 at 5 and 9
    EXPECT_EQ(f.popped(), 6u);
    EXPECT_EQ(f.pops, (std::vector<int>{0, 0, 1, 1, 1, 1, 0, 1, 1, 0}));
    EXPECT_EQ(f.drawn[0], 2);
    EXPECT_EQ(f.clips, (std::vector<std::pair<std::string, size_t>>{
                           {"idle", 17}, {"swim", 14}, {"takeoff", 4}}));
}

TEST(StampFigures, ThresholdsAreTheDocumentedOnes) {
    // Appearing at opacity 0.99 and half the median size is a pop; just below either is not.
    std::vector<Row> rows;
    for (int f = 2; f <= 10; ++f) rows.push_back({f, 0, f == 2 ? 0.99f : 1.0f, 1.0f, "a"});
    for (int f = 2; f <= 10; ++f) rows.push_back({f, 1, f == 2 ? 0.98f : 1.0f, 1.0f, "a"});
    for (int f = 2; f <= 10; ++f) rows.push_back({f, 2, 1.0f, f == 2 ? 0.5f : 1.0f, "a"});
    for (int f = 2; f <= 10; ++f) rows.push_back({f, 3, 1.0f, f == 2 ? 0.49f : 1.0f, "a"});
    const stamps::StampFigures f = stamps::stamp_figures(make_set(rows), 1, 10).at(0);
    EXPECT_EQ(f.pops_in, 2u);
    EXPECT_EQ(f.pops_out, 0u);
}

TEST(StampFigures, OverlapsArePairsCloserThanTheSumOfTheirBoundingRadii) {
    // Three stamps on a line at x = 0, 1.5, 3.5 with scales 1 (largest component) and a brush
    // radius 0.8: reach 1.6 per pair; the first two (1.5 apart) overlap, and the last two once
    // the third stays at 3.5; from frame 6 it is at 2.1, 0.6 from the second.
    std::vector<Row> rows;
    for (int f = 1; f <= 10; ++f)
        for (int id = 0; id < 3; ++id) rows.push_back({f, id, 1.0f, 1.0f, "swim"});
    stamps::StampSet set = make_set(rows);
    const uint32_t brush = set.intern("fish");
    for (const stamps::StampFrame& f : set.frames)
        for (uint32_t k = f.first; k < f.first + f.count; ++k) {
            StampInstance& s = set.stamps[k];
            s.brush = brush;
            const float x[3] = {0.0f, 1.5f, f.frame >= 6 ? 2.1f : 3.5f};
            s.position = glm::vec3(x[s.id], 0.0f, 0.0f);
        }
    EXPECT_FALSE(stamps::stamp_figures(set, 1, 10)[0].has_overlaps);  // no radii, no figure
    const stamps::BrushRadii radii{{"l/fish", 0.8}};
    const stamps::StampFigures f = stamps::stamp_figures(set, 1, 10, &radii)[0];
    EXPECT_TRUE(f.has_overlaps);
    EXPECT_EQ(f.overlaps_per_frame, (std::vector<int>{1, 1, 1, 1, 1, 2, 2, 2, 2, 2}));
    EXPECT_EQ(f.overlaps, 15u);
    EXPECT_DOUBLE_EQ(f.overlaps_mean(), 1.5);
}

}  // namespace
}  // namespace mstamp
