// `mstamp turntable`: writes one EXR per frame with the asset's stamp id, and bad input exits 2
// with one line naming the file or option, writing nothing.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render/image_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

const std::string kBrushes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/";

std::vector<std::string> files_in(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(CliTurntable, WritesOneExrPerFrameWithTheAssetAsStampZero) {
    test::ScratchDir dir;
    const std::string out = dir / "tt";
    const test::CliResult r = test::mstamp_cli("turntable " + kBrushes + "bird.glb --frames 3 --resolution 32x24 " +
                                               "--spp 1 --clip glide --threads 2 --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(files_in(out), (std::vector<std::string>{"bird.0001.exr", "bird.0002.exr", "bird.0003.exr"}));
    EXPECT_NE(r.output.find("clip 'glide'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("frame 3/3"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("3 frames in"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("per frame"), std::string::npos) << r.output;
    for (int f = 1; f <= 3; ++f) {
        const render::Image image = render::read_image(out + "/bird.000" + std::to_string(f) + ".exr");
        EXPECT_EQ(image.width, 32);
        EXPECT_EQ(image.height, 24);
        const int id = image.channel("stamp_id");
        ASSERT_GE(id, 0);
        EXPECT_EQ(image.at(16, 12, id), 0.0f) << "frame " << f << ": the bird is at the centre";
        EXPECT_EQ(image.at(16, 23, id), -1.0f) << "frame " << f << ": the ground is below";
        const auto frame = std::find_if(image.metadata.begin(), image.metadata.end(),
                                        [](const auto& kv) { return kv.first == "mstamp:frame"; });
        ASSERT_NE(frame, image.metadata.end());
        EXPECT_EQ(frame->second, std::to_string(f));
    }
}

TEST(CliTurntable, DefaultsPlayTheFirstClipAndNoneGivesTheRestPose) {
    test::ScratchDir dir;
    test::CliResult r = test::mstamp_cli("turntable " + kBrushes + "fish.glb --frames 1 --resolution 8x8 --spp 1 --out " +
                                         (dir / "a"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("clip 'swim'"), std::string::npos) << r.output;
    r = test::mstamp_cli("turntable " + kBrushes + "fish.glb --frames 1 --resolution 8x8 --spp 1 --clip none --out " +
                         (dir / "b"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("rest pose"), std::string::npos) << r.output;
    EXPECT_EQ(files_in(dir / "b"), std::vector<std::string>{"fish.0001.exr"});
}

TEST(CliTurntable, BadInputExitsTwoNamingTheFileOrOptionAndWritesNothing) {
    test::ScratchDir dir;
    const std::string out = dir / "never";
    test::write_text(dir / "notes.txt", "not an asset\n");
    test::write_text(dir / "broken.glb", "glTF garbage");
    const std::string fish = kBrushes + "fish.glb";
    struct Case {
        std::string args;
        std::vector<std::string> fragments;
    };
    const std::vector<Case> cases = {
        {dir / "missing.glb", {"missing.glb"}},
        {dir / "notes.txt", {"notes.txt", ".gltf/.glb"}},
        {dir / "broken.glb", {"broken.glb"}},
        {fish + " --clip swimm", {"fish.glb", "'swimm'", "swim, turn"}},
        {fish + " --frames 0", {"--frames", "got 0"}},
        {fish + " --frames many", {"--frames", "many"}},
        {fish + " --resolution 32by24", {"--resolution", "32by24"}},
        {fish + " --resolution 0x24", {"--resolution", "0x24"}},
        {fish + " --resolution 32x", {"--resolution"}},
        {fish + " --spp 0", {"--spp"}},
        {fish + " --speed 2", {"--speed"}},
        {"", {"ASSET"}},
    };
    for (const Case& c : cases) {
        const test::CliResult r = test::mstamp_cli("turntable " + c.args + " --out " + out);
        EXPECT_EQ(r.code, 2) << c.args << ": " << r.output;
        for (const std::string& f : c.fragments)
            EXPECT_NE(r.output.find(f), std::string::npos) << c.args << ": '" << r.output << "' lacks '" << f << "'";
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.args << ": " << r.output;
        EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
    }
}

}  // namespace
}  // namespace mstamp
