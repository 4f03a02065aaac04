// The brush commands: make-brushes reproduces the shipped files, pose writes meshes, info
// describes glTF assets, and bad input exits 2 with one line.
#include <gtest/gtest.h>

#include <string>

#include "core/atomic_file.h"
#include "core/io/ply_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

const std::string kBrushes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/";

TEST(BrushCli, MakeBrushesReproducesTheShippedFiles) {
    test::ScratchDir dir;
    const test::CliResult r = test::mstamp_cli("make-brushes --out " + dir.path().string());
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* f : {"fish.glb", "butterfly.glb", "bird.glb", "dancer.glb"}) {
        const std::string made = core::read_file(dir / f);
        EXPECT_EQ(made, core::read_file(kBrushes + f)) << f << " differs from scenes/brushes";
        EXPECT_LT(made.size(), 64u * 1024u) << f;
    }
}

TEST(BrushCli, PoseWritesPlyAndObj) {
    test::ScratchDir dir;
    test::CliResult r =
        test::mstamp_cli("pose " + kBrushes + "fish.glb swim 0.25 --out " + (dir / "fish.ply"));
    ASSERT_EQ(r.code, 0) << r.output;
    const core::Frame f = core::read_ply(dir / "fish.ply");
    EXPECT_EQ(f.size(), 278u);
    EXPECT_TRUE(f.is_mesh());
    r = test::mstamp_cli("pose " + kBrushes + "butterfly.glb takeoff 0.5 --mode once --out " +
                         (dir / "b.obj"));
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string obj = core::read_file(dir / "b.obj");
    EXPECT_NE(obj.find("\nv "), std::string::npos);
    EXPECT_NE(obj.find("\nf "), std::string::npos);
    r = test::mstamp_cli("pose spring - 0 --params coils=8,bend=0.5 --out " + (dir / "s.obj"));
    ASSERT_EQ(r.code, 0) << r.output;
    // Held at 0.5 s, any time gives the pose of 0.5 s.
    r = test::mstamp_cli("pose " + kBrushes + "fish.glb swim 7 --mode hold --hold 0.5 --out " +
                         (dir / "h.obj"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("clip time 0.5 s"), std::string::npos) << r.output;
    r = test::mstamp_cli("pose " + kBrushes + "fish.glb swim 0.5 --out " + (dir / "h2.obj"));
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string held = core::read_file(dir / "h.obj"),
                      direct = core::read_file(dir / "h2.obj");
    EXPECT_EQ(held.substr(held.find('\n')), direct.substr(direct.find('\n')));  // all but the title
    // Deformers on a glTF brush: a bent fish is another mesh of the same size; bend 0 is the
    // undeformed pose.
    r = test::mstamp_cli("pose " + kBrushes + "fish.glb swim 0.5 --params bend=0.6,twist=0.3 --out " +
                         (dir / "b.obj"));
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string bent = core::read_file(dir / "b.obj");
    EXPECT_NE(bent.substr(bent.find('\n')), direct.substr(direct.find('\n')));
    EXPECT_EQ(std::count(bent.begin(), bent.end(), '\n'), std::count(direct.begin(), direct.end(), '\n'));
    r = test::mstamp_cli("pose " + kBrushes + "fish.glb swim 0.5 --params bend=0,stretch=1 --out " + (dir / "z.obj"));
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string zero = core::read_file(dir / "z.obj");
    EXPECT_EQ(zero.substr(zero.find('\n')), direct.substr(direct.find('\n')));
    r = test::mstamp_cli("pose petal - 0 --params curl=0.5,taper=-0.5,bend_axis=1 --out " + (dir / "l.obj"));
    ASSERT_EQ(r.code, 0) << r.output;
}

TEST(BrushCli, PoseBadInputExitsTwo) {
    test::ScratchDir dir;
    test::CliResult r =
        test::mstamp_cli("pose " + kBrushes + "fish.glb swimm 0.25 --out " + (dir / "p.ply"));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.output, "fish.glb: animation 'swimm' not found; clips: swim, turn\n");
    r = test::mstamp_cli("pose " + kBrushes + "fish.glb swim soon --out " + (dir / "p.ply"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("TIME must be a number"), std::string::npos) << r.output;
    r = test::mstamp_cli("pose " + kBrushes + "fish.glb swim 0 --out " + (dir / "p.stl"));
    EXPECT_EQ(r.code, 2);
    r = test::mstamp_cli("pose leaf - 0 --params curly=1 --out " + (dir / "p.obj"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("leaf: unknown parameter 'curly'"), std::string::npos) << r.output;
    r = test::mstamp_cli("pose " + kBrushes + "fish.glb swim 0 --params coils=3 --out " + (dir / "p.obj"));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.output, "fish.glb: unknown parameter 'coils'; parameters: stretch, taper, twist, bend, bend_axis\n");
    const std::string cut = core::read_file(kBrushes + "bird.glb").substr(0, 5000);
    test::write_text(dir / "cut.glb", cut);
    r = test::mstamp_cli("pose " + (dir / "cut.glb") + " flap 0 --out " + (dir / "p.obj"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("cut.glb: "), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(BrushCli, InfoDescribesGltf) {
    test::CliResult r = test::mstamp_cli("info " + kBrushes + "fish.glb");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("'spine': 4 joints"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("swim"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("turn              1.5 s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("brush      radius 1 "), std::string::npos) << r.output;
    r = test::mstamp_cli("info " + std::string(MSTAMP_SOURCE_DIR) + "/tests/data/SimpleSkin.gltf");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("animation_0       5.5 s"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mstamp
