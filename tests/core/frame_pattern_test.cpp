// Frame patterns: formatting, matching, directory scans.
#include "core/io/frame_pattern.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace mstamp::core {
namespace {

TEST(FramePattern, HashPadding) {
    FramePattern p("sim/water.####.ply");
    EXPECT_TRUE(p.is_sequence());
    EXPECT_EQ(p.path(42), "sim/water.0042.ply");
    EXPECT_EQ(p.path(12345), "sim/water.12345.ply");
    EXPECT_EQ(p.match("sim/water.0042.ply"), 42);
    EXPECT_EQ(p.match("water.0042.ply"), 42);
    EXPECT_EQ(p.match("sim/water.042.ply"), std::nullopt);
    EXPECT_EQ(p.match("sim/water.00a2.ply"), std::nullopt);
    EXPECT_EQ(p.match("sim/water.0042.obj"), std::nullopt);
}

TEST(FramePattern, PrintfStyle) {
    FramePattern p("cloth.%04d.obj");
    EXPECT_EQ(p.path(7), "cloth.0007.obj");
    EXPECT_EQ(p.match("cloth.0007.obj"), 7);
    FramePattern q("f%d.ply");
    EXPECT_EQ(q.path(7), "f7.ply");
    EXPECT_EQ(q.match("f12.ply"), 12);
}

TEST(FramePattern, SingleFileAndErrors) {
    FramePattern p("mesh.ply");
    EXPECT_FALSE(p.is_sequence());
    EXPECT_EQ(p.path(3), "mesh.ply");
    test::expect_error([] { FramePattern("a.##.b.##.ply"); }, {"more than one frame-number field"});
}

TEST(FramePattern, ScansTheFolder) {
    test::ScratchDir dir;
    for (int f : {3, 1, 2, 10}) test::write_text(dir / ("p." + std::string(f < 10 ? "000" : "00") + std::to_string(f) + ".ply"), "");
    test::write_text(dir / "p.0005.txt", "");
    test::write_text(dir / "other.0004.ply", "");
    FramePattern p(dir / "p.####.ply");
    EXPECT_EQ(p.frames_on_disk(), (std::vector<int>{1, 2, 3, 10}));
}

}  // namespace
}  // namespace mstamp::core
