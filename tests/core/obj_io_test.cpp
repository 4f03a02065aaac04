// OBJ reader: corner forms, negative indices, polygon fans, normals, and malformed lines.
#include "core/io/obj_io.h"

#include <gtest/gtest.h>

#include "core/io/frame_reader.h"
#include "tests/test_util.h"

namespace mstamp::core {
namespace {

TEST(Obj, ReadsVerticesAndFanTriangulatesPolygons) {
    const Frame f = parse_obj(
        "# a quad and a pentagon\n"
        "o thing\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0.5 0\n"
        "g g1\nusemtl red\ns off\n"
        "f 1 2 3 4\n"
        "f 2 5 3\n",
        "a.obj");
    ASSERT_EQ(f.size(), 5u);
    EXPECT_EQ(f.positions[4], glm::vec3(2, 0.5f, 0));
    const std::vector<glm::uvec3> expected = {{0, 1, 2}, {0, 2, 3}, {1, 4, 2}};
    EXPECT_EQ(f.triangles, expected);
    EXPECT_FALSE(f.has_normals());
    EXPECT_TRUE(f.attributes.empty());
}

TEST(Obj, AllCornerFormsAndNegativeIndices) {
    const Frame f = parse_obj(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
        "vt 0 0\nvt 1 0\nvt 0 1\n"
        "vn 0 0 1\n"
        "f 1/1/1 2/2/1 3/3/1\n"
        "f 1//1 2//1 3//1\n"
        "f 1/1 2/2 3/3\n"
        "v 5 5 5\n"
        "f -4 -3 -1\n"
        "f -4/-3/-1 -3/-2/-1 -1/-1/-1\n",
        "b.obj");
    ASSERT_EQ(f.size(), 4u);
    const std::vector<glm::uvec3> expected = {
        {0, 1, 2}, {0, 1, 2}, {0, 1, 2}, {0, 1, 3}, {0, 1, 3}};
    EXPECT_EQ(f.triangles, expected);
    ASSERT_TRUE(f.has_normals());
    EXPECT_EQ(f.normals[0], glm::vec3(0, 0, 1));
    EXPECT_EQ(f.normals[2], glm::vec3(0, 0, 1));
}

TEST(Obj, NormalsAreAveragedPerVertexAndFilledWhereMissing) {
    const Frame f = parse_obj(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
        "vn 0 0 2\nvn 0 1 0\n"
        "f 1//1 2//1 3//1\n"
        "f 1//2 4 2\n",  // vertex 1 gets two normals; vertex 4 none
        "c.obj");
    ASSERT_TRUE(f.has_normals());
    const float s = 1.0f / std::sqrt(2.0f);
    EXPECT_NEAR(f.normals[0].y, s, 1e-6f);
    EXPECT_NEAR(f.normals[0].z, s, 1e-6f);
    // Vertex 4 lies only on the face (0, 3, 1): (0,0,1) x (1,0,0) = +y.
    EXPECT_NEAR(f.normals[3].y, 1.0f, 1e-6f);
    EXPECT_NEAR(f.normals[2].z, 1.0f, 1e-6f);
}

TEST(Obj, VertexColoursBecomeAttributesAndContinuationLinesJoin) {
    const Frame f = parse_obj(
        "v 0 0 0 1 0.5 0.25\nv 1 0 0 0 0 1\nv 0 1 \\\n  0 0.2 0.2 0.2\nf 1 2 3\n", "d.obj");
    ASSERT_EQ(f.size(), 3u);
    EXPECT_EQ(f.positions[2], glm::vec3(0, 1, 0));
    ASSERT_NE(f.attribute("Cd.g"), nullptr);
    EXPECT_EQ(f.attribute("Cd.r")->values, (std::vector<float>{1, 0, 0.2f}));
    EXPECT_EQ(f.attribute("Cd.g")->values, (std::vector<float>{0.5f, 0, 0.2f}));
    EXPECT_EQ(f.attribute("Cd.b")->values, (std::vector<float>{0.25f, 1, 0.2f}));
}

TEST(Obj, ReadsThroughTheFrameDispatch) {
    test::ScratchDir dir;
    test::write_text(dir / "cloth.0001.OBJ", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n");
    const Frame f = read_frame_file(dir / "cloth.0001.OBJ");
    EXPECT_EQ(f.size(), 3u);
    EXPECT_EQ(f.triangles.size(), 1u);
    EXPECT_TRUE(is_frame_file("x.obj"));
}

TEST(Obj, MalformedLinesNameFileAndLine) {
    const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    auto bad = [&](const std::string& body, std::initializer_list<std::string> fragments) {
        test::expect_error([&] { parse_obj(head + body, "bad.obj"); }, fragments);
    };
    bad("v 1 2\n", {"bad.obj:4: ", "'v' takes 3 or 4 coordinates"});
    bad("v 1 2 x\n", {"bad.obj:4: ", "expected a number, got 'x'"});
    bad("\n\nf 1 2\n", {"bad.obj:6: ", "at least 3 corners"});
    bad("f 1 2 4\n", {"bad.obj:4: ", "vertex index 4 is out of range (3 defined so far)"});
    bad("f 1 2 0\n", {"bad.obj:4: ", "vertex index 0 is out of range"});
    bad("f -1 -2 -4\n", {"bad.obj:4: ", "vertex index -4 is out of range"});
    bad("f 1//1 2//1 3//1\n", {"bad.obj:4: ", "normal index 1 is out of range (0 defined so far)"});
    bad("vt 0 0\nf 1/2 2/1 3/1\n", {"bad.obj:5: ", "texture coordinate index 2 is out of range"});
    bad("f 1/ 2 3\n", {"bad.obj:4: ", "malformed face corner '1/'"});
    bad("f 1/x 2 3\n", {"bad.obj:4: ", "expected a texture coordinate index, got 'x'"});
    bad("f 1/1/ 2 3\n", {"bad.obj:4: ", "malformed face corner '1/1/'"});
    bad("f a 2 3\n", {"bad.obj:4: ", "expected a vertex index, got 'a'"});
    bad("vn 0 1\n", {"bad.obj:4: ", "'vn' takes 3 components"});
    bad("bogus 1 2\n", {"bad.obj:4: ", "unknown statement 'bogus'"});
    bad("v 0 0 0 1 1 1\n",
        {"bad.obj:4: ", "vertex colours must be given for every vertex or none"});
    bad("v 1 2 nan\n", {"bad.obj:4: ", "expected a finite number, got 'nan'"});
}

TEST(Obj, MissingFileNamesIt) {
    test::ScratchDir dir;
    test::expect_error([&] { read_frame_file(dir / "gone.obj"); }, {"gone.obj"});
}

}  // namespace
}  // namespace mstamp::core
