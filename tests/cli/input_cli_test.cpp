// mstamp info on OBJ and OpenVDB input: descriptions, and one-line errors with exit code 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "tests/cli_util.h"
#include "tests/test_util.h"
#include "tests/vdb_writer.h"

namespace mstamp {
namespace {

bool has(const test::CliResult& r, const std::string& s) {
    return r.output.find(s) != std::string::npos;
}

/// Exit code 2 and exactly one line containing `expected`.
void expect_one_line_error(const std::string& args, const std::string& expected) {
    const test::CliResult r = test::mstamp_cli(args);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_TRUE(has(r, expected)) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(CliInput, InfoDescribesAnObjSequence) {
    test::ScratchDir dir;
    test::write_text(dir / "cloth.0001.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    test::write_text(dir / "cloth.0002.obj", "v 0 0 0\nv 1 0 0.5\nv 1 1 0.5\nv 0 1 0\nf 1 2 3 4\n");
    const test::CliResult r = test::mstamp_cli("info '" + (dir / "cloth.####.obj") + "'");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(has(r, "frames     1-2 (2)")) << r.output;
    EXPECT_TRUE(has(r, "points     4")) << r.output;
    EXPECT_TRUE(has(r, "triangles  2")) << r.output;
    EXPECT_TRUE(has(r, "bounds     (0, 0, 0) .. (1, 1, 0.5)")) << r.output;
}

TEST(CliInput, InfoDescribesAVdbPointsFile) {
    test::ScratchDir dir;
    test::VdbPoints in;
    for (int i = 0; i < 20; ++i) {
        in.P.push_back({0.1f * float(i), 1.0f, -0.5f});
        in.id.push_back(100 + i);
        in.age.push_back(float(i));
        in.Cd.push_back({0.5f, 0.25f, float(i) / 19.0f});
    }
    auto density = openvdb::FloatGrid::create();
    density->setName("density");
    test::write_vdb(dir / "splash.vdb", {test::make_point_grid(in), density});
    const test::CliResult r = test::mstamp_cli("info " + (dir / "splash.vdb"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(has(r, "points     20")) << r.output;
    EXPECT_TRUE(has(r, "points (points)")) << r.output;
    EXPECT_TRUE(has(r, "density (float)")) << r.output;
    EXPECT_TRUE(has(r, "channels   position, id")) << r.output;
    for (const char* name : {"age", "Cd.x", "Cd.z", "id"})
        EXPECT_TRUE(has(r, std::string("    ") + name)) << name;
    EXPECT_TRUE(has(r, "age                         0 .. 19")) << r.output;
}

TEST(CliInput, InfoBadObjAndVdbExitTwoWithOneLine) {
    test::ScratchDir dir;
    expect_one_line_error("info " + (dir / "gone.obj"), "gone.obj: no such file");
    test::write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 x 0\nf 1 2 3\n");
    expect_one_line_error("info " + (dir / "bad.obj"), "bad.obj:3: expected a number, got 'x'");
    test::write_text(dir / "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    expect_one_line_error("info " + (dir / "range.obj"),
                          "range.obj:4: vertex index 9 is out of range");

    test::write_density_vdb(dir / "smoke.vdb");
    expect_one_line_error("info " + (dir / "smoke.vdb"),
                          "smoke.vdb: no PointDataGrid in the file (grids: density (float))");
    expect_one_line_error("info " + (dir / "gone.vdb"), "gone.vdb: no such file");
    test::write_text(dir / "junk.vdb", "not a vdb\n");
    expect_one_line_error("info " + (dir / "junk.vdb"), "junk.vdb: cannot read VDB file");

    test::VdbPoints in;
    for (int i = 0; i < 3000; ++i) in.P.push_back({0.01f * float(i), 0.0f, 0.0f});
    test::write_point_vdb(dir / "full.vdb", in);
    std::ifstream full(dir / "full.vdb", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(full)), {});
    test::write_text(dir / "cut.vdb", bytes.substr(0, bytes.size() / 2));
    expect_one_line_error("info " + (dir / "cut.vdb"), "cut.vdb: ");
}

}  // namespace
}  // namespace mstamp
