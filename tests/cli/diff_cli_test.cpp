// `mstamp diff` and `mstamp info` on EXR images: exit codes and output.
#include <string>

#include <gtest/gtest.h>

#include "render/image_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

const std::string kGolden = std::string(MSTAMP_SOURCE_DIR) + "/tests/golden/cornell_box.exr";

TEST(CliDiff, IdenticalImagesPassAndAChangedOneFailsOverMax) {
    test::CliResult r = test::mstamp_cli("diff " + kGolden + " " + kGolden + " --max 0");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("flip 0"), std::string::npos) << r.output;

    test::ScratchDir dir;
    render::Image image = render::read_image(kGolden);
    for (int y = 20; y < 40; ++y)
        for (int x = 20; x < 40; ++x)
            for (int c = 0; c < 3; ++c)
                image.pixels[(size_t(y) * size_t(image.width) + size_t(x)) * image.channels.size() + size_t(c)] = 1.0f;
    render::write_exr(dir / "changed.exr", image);
    r = test::mstamp_cli("diff " + kGolden + " " + (dir / "changed.exr") + " --max 0.01 --heatmap " +
                         (dir / "heat.png"));
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("over --max"), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::exists(dir / "heat.png"));
    r = test::mstamp_cli("diff " + kGolden + " " + (dir / "changed.exr") + " --metric rmse --channels R,G,B,A");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("rmse "), std::string::npos) << r.output;
    r = test::mstamp_cli("diff " + kGolden + " " + (dir / "changed.exr") + " --metric psnr --max 60");
    EXPECT_EQ(r.code, 1) << r.output;
}

TEST(CliDiff, BadInputExitsTwo) {
    test::ScratchDir dir;
    test::CliResult r = test::mstamp_cli("diff " + kGolden + " " + (dir / "nope.exr"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("nope.exr: no such file"), std::string::npos) << r.output;
    r = test::mstamp_cli("diff " + kGolden + " " + kGolden + " --channels X,Y,Z");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("has no channel 'X'"), std::string::npos) << r.output;
    r = test::mstamp_cli("diff " + kGolden + " " + kGolden + " --metric ssim");
    EXPECT_EQ(r.code, 2);
    test::write_text(dir / "bad.exr", "garbage");
    r = test::mstamp_cli("diff " + (dir / "bad.exr") + " " + kGolden);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("bad.exr"), std::string::npos) << r.output;
}

TEST(CliInfo, DescribesAnExr) {
    const test::CliResult r = test::mstamp_cli("info " + kGolden);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("resolution 64x64"), std::string::npos) << r.output;
    for (const char* c : {"albedo.R", "N.X", "stamp_id", "cluster_id", "mstamp:samples"})
        EXPECT_NE(r.output.find(c), std::string::npos) << c << "\n" << r.output;
}

}  // namespace
}  // namespace mstamp
