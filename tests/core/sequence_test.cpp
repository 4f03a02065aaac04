// Sequences: frame ranges, missing frames, streaming and derived velocities.
#include "core/io/sequence.h"

#include <gtest/gtest.h>

#include "core/io/frame_pattern.h"
#include "core/io/ply_io.h"
#include "tests/test_util.h"

namespace mstamp::core {
namespace {

// Particle i at frame f sits at p_i(t) = (i + t^2, sin(i), 2t), t = f / fps; particles are
// written in a shuffled order per frame so that only ids connect them.
glm::vec3 analytic(int i, double t) { return {float(i + t * t), float(std::sin(i)), float(2 * t)}; }
glm::vec3 analytic_velocity(double t) { return {float(2 * t), 0.0f, 2.0f}; }

void write_particles(const std::string& pattern, int first, int last, double fps, bool with_ids) {
    FramePattern p(pattern);
    for (int f = first; f <= last; ++f) {
        Frame fr;
        for (int k = 0; k < 20; ++k) {
            const int i = with_ids ? (k * 7 + f) % 20 : k;
            fr.positions.push_back(analytic(i, f / fps));
            if (with_ids) fr.ids.push_back(i);
        }
        write_ply(p.path(f), fr);
    }
}

TEST(Sequence, RangeAndStreaming) {
    test::ScratchDir dir;
    write_particles(dir / "w.####.ply", 3, 9, 24.0, true);
    Sequence s = Sequence::open(dir / "w.####.ply");
    EXPECT_EQ(s.first_frame(), 3);
    EXPECT_EQ(s.last_frame(), 9);
    EXPECT_TRUE(s.missing_frames().empty());
    for (int f = 3; f <= 9; ++f) EXPECT_EQ(s.frame(f).frame, f);
}

TEST(Sequence, CentralDifferencesThroughIdsMatchAnalyticMotion) {
    test::ScratchDir dir;
    const double fps = 30.0;
    write_particles(dir / "w.%04d.ply", 1, 6, fps, true);
    Sequence s = Sequence::open(dir / "w.%04d.ply", {fps});
    for (int f = 2; f <= 5; ++f) {
        const Frame fr = s.frame(f);
        ASSERT_TRUE(fr.has_velocities());
        for (size_t k = 0; k < fr.size(); ++k) {
            const glm::vec3 expected = analytic_velocity(f / fps);  // exact for a quadratic
            EXPECT_NEAR(fr.velocities[k].x, expected.x, 1e-3) << f << " " << k;
            EXPECT_NEAR(fr.velocities[k].y, 0.0f, 1e-4);
            EXPECT_NEAR(fr.velocities[k].z, expected.z, 1e-3);
        }
    }
    // One-sided at the ends: the z motion is linear and stays exact.
    const Frame first = s.frame(1);
    EXPECT_NEAR(first.velocities[0].z, 2.0f, 1e-3);
}

TEST(Sequence, VertexIndexDifferencesWithoutIds) {
    test::ScratchDir dir;
    write_particles(dir / "m.####.ply", 1, 3, 24.0, false);
    Sequence s = Sequence::open(dir / "m.####.ply");
    const Frame fr = s.frame(2);
    EXPECT_NEAR(fr.velocities[4].x, 2.0 * 2 / 24.0, 1e-3);
}

TEST(Sequence, MissingFrameInTheMiddleIsReported) {
    test::ScratchDir dir;
    write_particles(dir / "w.####.ply", 1, 5, 24.0, true);
    std::filesystem::remove(dir / "w.0003.ply");
    Sequence s = Sequence::open(dir / "w.####.ply");
    EXPECT_EQ(s.missing_frames(), (std::vector<int>{3}));
    EXPECT_NO_THROW(s.frame(1));
    test::expect_error([&] { s.frame(3); }, {"w.0003.ply", "frame 3 is missing"});
}

TEST(Sequence, NothingMatches) {
    test::ScratchDir dir;
    test::expect_error([&] { Sequence::open(dir / "none.####.ply"); }, {"none.####.ply", "no files match"});
    test::expect_error([&] { Sequence::open(dir / "none.ply"); }, {"none.ply", "no such file"});
}

}  // namespace
}  // namespace mstamp::core
