// End-to-end tests of the mstamp command line: exit codes and messages.
#include <string>

#include <gtest/gtest.h>

#include "core/frame.h"
#include "core/io/ply_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

const std::string kDemo = std::string(MSTAMP_SOURCE_DIR) + "/scenes/demo/wave.####.ply";

TEST(Cli, HelpAndUnknownCommand) {
    EXPECT_EQ(test::mstamp_cli("--help").code, 0);
    const test::CliResult r = test::mstamp_cli("frobnicate");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("unknown command 'frobnicate'"), std::string::npos);
    EXPECT_EQ(test::mstamp_cli("info --help").code, 0);
}

TEST(Cli, InfoDescribesTheDemo) {
    const test::CliResult r = test::mstamp_cli("info '" + kDemo + "'");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("frames     1-12 (12)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("points     256"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("triangles  450"), std::string::npos) << r.output;
}

TEST(Cli, InfoBadInputExitsTwoWithOneLine) {
    test::ScratchDir dir;
    test::CliResult r = test::mstamp_cli("info " + (dir / "missing.ply"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("missing.ply: no such file"), std::string::npos) << r.output;

    core::Frame f;
    for (int i = 0; i < 100; ++i) f.positions.push_back({float(i), 0, 0});
    std::string bytes = core::encode_ply(f);
    bytes.resize(bytes.size() - 600);
    test::write_text(dir / "water.0042.ply", bytes);
    r = test::mstamp_cli("info " + (dir / "water.0042.ply"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("water.0042.ply: header declares 100 vertices, file ends after 50"),
              std::string::npos)
        << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;

    core::write_ply(dir / "s.0001.ply", f);
    core::write_ply(dir / "s.0003.ply", f);
    r = test::mstamp_cli("info '" + (dir / "s.####.ply") + "'");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("s.0002.ply: 1 frame(s) missing from the sequence: 2"), std::string::npos) << r.output;

    r = test::mstamp_cli("info a b");
    EXPECT_EQ(r.code, 2);
    r = test::mstamp_cli("info " + kDemo + " --bogus 3");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("unknown option --bogus"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mstamp
