// Colour management on the command line: render.color and --ocio/--display/--view choose the
// view of the contact sheet and heat maps; a config that cannot be used exits 2 naming the
// place, before any frame is written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "render/image_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

namespace fs = std::filesystem;

const std::string kScenes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/";

/// A config whose one view encodes display = linear^0.5.
std::string write_config(const test::ScratchDir& dir) {
    return test::write_sqrt_ocio_config(dir / "sqrt.ocio", false);
}

std::string write_scene(const test::ScratchDir& dir, const std::string& color) {
    for (const char* folder : {"demo", "brushes", "shaders"})
        if (!fs::exists(dir / folder)) fs::create_directory_symlink(kScenes + folder, dir / folder);
    const std::string path = dir / "shot.json";
    test::write_text(path, R"({"format": "mstamp.scene/1",
 "frames": {"start": 1, "end": 2, "fps": 24},
 "input": {"type": "mesh", "path": "demo/wave.####.ply"},
 "layers": [{"name": "butterflies", "select": {"feature": "P.y", "gt": 0.06},
   "cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3.0, "velocity": "cluster"},
   "brushes": {"butterfly": {"path": "brushes/butterfly.glb"}}, "shader": {"path": "shaders/butterfly.lua"}}],
 "render": {"resolution": [16, 8], "samples": 1,
   "camera": {"position": [0, 1.5, 2], "look_at": [0, 0, 0], "fov": 40},)" +
                               color + R"( "output": "out/shot.####.exr"}})");
    return path;
}

TEST(ColorCli, AnUnusableConfigExitsTwoNamingThePlaceBeforeAnyFrame) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir, R"("color": {"config": "missing.ocio"},)");
    test::CliResult r = test::mstamp_cli("render " + scene);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(scene + ":/render/color/config: " + (dir / "missing.ocio")),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "out"));

    const std::string config = write_config(dir);
    const std::string good =
        write_scene(dir, R"("color": {"config": "sqrt.ocio", "view": "film"},)");
    r = test::mstamp_cli("render " + good);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("display 'monitor' has no view 'film'; views: sqrt"), std::string::npos)
        << r.output;

    const std::string textures =
        write_scene(dir, R"("color": {"config": "sqrt.ocio", "texture_space": "nope"},)");
    r = test::mstamp_cli("render " + textures);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("/render/color/config: " + config +
                            ": no colour space 'nope'; colour spaces: linear, sqrt_encoded"),
              std::string::npos)
        << r.output;

    const std::string plain = write_scene(dir, "");
    r = test::mstamp_cli("render " + plain + " --ocio " + (dir / "nope.ocio"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("mstamp render --ocio/--display/--view: " + (dir / "nope.ocio")),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "out"));

    r = test::mstamp_cli("diff " + plain + " " + plain + " --heatmap " + (dir / "h.png") +
                         " --ocio " + (dir / "nope.ocio"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_FALSE(fs::exists(dir / "h.png"));
}

TEST(ColorCli, TheContactSheetGoesThroughTheConfigsView) {
    test::ScratchDir dir;
    const std::string config = write_config(dir);
    const std::string scene = write_scene(dir, R"("color": {"config": "sqrt.ocio"},)");
    test::CliResult r = test::mstamp_cli("render " + scene);
    ASSERT_EQ(r.code, 0) << r.output;
    const render::Image sheet = render::read_image(dir / "out/shot.contact.png");
    // The sheet from the built-in view of the same frames, for comparison.
    r = test::mstamp_cli("render " + scene + " --set '/render/color={}' --out " +
                         (dir / "builtin"));
    ASSERT_EQ(r.code, 0) << r.output;
    const render::Image builtin = render::read_image(dir / "builtin/shot.contact.png");
    ASSERT_EQ(sheet.width, builtin.width);
    // Where the built-in view shows a dark value (below its knee, plain sRGB), the config's view
    // shows its square root: sRGB⁻¹(code) → linear → √.
    int checked = 0;
    for (int y = 0; y < sheet.height; ++y)
        for (int x = 0; x < sheet.width; ++x) {
            const double e = builtin.at(x, y, 0);
            if (e < 0.2 || e > 0.79) continue;
            const double linear = e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
            EXPECT_NEAR(sheet.at(x, y, 0), std::sqrt(linear), 1.5 / 255) << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, 10);
}

}  // namespace
}  // namespace mstamp
