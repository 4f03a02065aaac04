// Pose reuse of the shipped shots with deforming shaders, at their shipped sizes (issue 19:
// above 90% in the render summary). Poses are shared over the whole shot, so the figure only
// means something at full length and scale; the cloth shots are simulated here in seconds
// (about 7 s each), rendered at a handful of pixels with one sample and the sheet hidden,
// which changes nothing in how stamps are posed. The fluid shots (fish_bump 92.5%, birds_bump
// 91.2%, collide 94.0%) take minutes to simulate at their shipped scale; scenes/shaders/README.md
// gives the command that measures them.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

class PoseReuse : public ::testing::TestWithParam<const char*> {};

TEST_P(PoseReuse, AboveNinetyPercentAtTheShippedSize) {
    const std::string shot = GetParam();
    test::ScratchDir dir;
    const std::string scene = std::string(MSTAMP_SOURCE_DIR) + "/scenes/shots/" + shot + ".json";
    const test::CliResult r = test::mstamp_cli(
        "render " + scene + " --spp 1 --resolution 16x9 --set '/render/base/mode=\"hidden\"'" +
        " --set '/render/aovs=[]' --set /input/simulate/cache=" + (dir / "cache") + " --out " + (dir / "frames"));
    ASSERT_EQ(r.code, 0) << r.output;
    std::smatch m;
    const std::regex summary(R"(rendered 120 frame\(s\).* poses built (\d+), reused (\d+) \()");
    ASSERT_TRUE(std::regex_search(r.output, m, summary)) << r.output;
    const double built = std::stod(m[1]), reused = std::stod(m[2]);
    EXPECT_GT(reused / (built + reused), 0.90) << shot << ": " << built << " built, " << reused << " reused";
}

INSTANTIATE_TEST_SUITE_P(ClothShots, PoseReuse, ::testing::Values("springs", "butterfly_wave", "butterfly_drape"));

}  // namespace
}  // namespace mstamp
