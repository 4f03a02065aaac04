// The complete example scene of scenes/README.md loads and renders as the page says.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "render/image_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

namespace fs = std::filesystem;

const std::string kScenes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/";

// The ```json block after the <!-- example-scene --> marker of scenes/README.md.
std::string example_scene() {
    const std::string page = core::read_file(kScenes + "README.md");
    const size_t marker = page.find("<!-- example-scene -->");
    if (marker == std::string::npos) return "";
    const size_t open = page.find("```json\n", marker);
    const size_t close = page.find("\n```", open + 8);
    if (open == std::string::npos || close == std::string::npos) return "";
    return page.substr(open + 8, close - open - 8);
}

TEST(SceneDoc, CompleteExampleRenders) {
    const std::string text = example_scene();
    ASSERT_FALSE(text.empty()) << "no example scene in scenes/README.md";
    // Saved beside demo/, brushes/ and shaders/, as the page says: the same relative paths work.
    test::ScratchDir dir;
    for (const char* folder : {"demo", "brushes", "shaders"}) fs::create_directory_symlink(kScenes + folder, dir / folder);
    test::write_text(dir / "example.json", text);

    test::CliResult r =
        test::mstamp_cli("render " + (dir / "example.json") + " --frames 6 --resolution 32x18 --spp 1");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
    const render::Image image = render::read_image(dir / "out/example/example.0006.exr");
    EXPECT_EQ(image.width, 32);
    EXPECT_EQ(image.height, 18);
    for (const char* c : {"R", "A", "albedo.R", "N.X", "Z", "stamp_id", "cluster_id"}) EXPECT_GE(image.channel(c), 0) << c;
    EXPECT_LT(image.channel("brush"), 0) << "only the AOVs the example lists";

    // --out replaces the folder of the output pattern, not the file names.
    r = test::mstamp_cli("render " + (dir / "example.json") + " --frames 6 --resolution 32x18 --spp 1 --out " +
                         (dir / "elsewhere"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir / "elsewhere/example.0006.exr"));
}

}  // namespace
}  // namespace mstamp
