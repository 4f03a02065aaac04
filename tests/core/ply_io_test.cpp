// PLY reader and writer: round trips, format agreement, and every malformed-input case.
#include "core/io/ply_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "tests/test_util.h"

namespace mstamp::core {
namespace {

Frame sample_frame(bool mesh) {
    Frame f;
    for (int i = 0; i < 7; ++i) {
        f.positions.push_back({0.5f * float(i), -1.25f + float(i * i), 3.0f / float(i + 1)});
        f.velocities.push_back({1.0f, float(i), -2.5f});
        f.normals.push_back({0.0f, 1.0f, 0.0f});
        f.ids.push_back(1000 + i * 3);
    }
    f.set_attribute("age", {0, 1, 2, 3, 4, 5, 6});
    f.set_attribute("temperature", {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f});
    if (mesh) f.triangles = {{0, 1, 2}, {2, 3, 4}, {4, 5, 6}};
    return f;
}

void expect_same(const Frame& a, const Frame& b) {
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a.positions[i], b.positions[i]) << i;
        EXPECT_EQ(a.velocities[i], b.velocities[i]) << i;
        EXPECT_EQ(a.normals[i], b.normals[i]) << i;
        EXPECT_EQ(a.ids[i], b.ids[i]) << i;
    }
    ASSERT_EQ(a.attributes.size(), b.attributes.size());
    for (size_t k = 0; k < a.attributes.size(); ++k) {
        EXPECT_EQ(a.attributes[k].name, b.attributes[k].name);
        EXPECT_EQ(a.attributes[k].values, b.attributes[k].values);
    }
    EXPECT_EQ(a.triangles, b.triangles);
}

class PlyRoundTrip : public ::testing::TestWithParam<PlyFormat> {};

TEST_P(PlyRoundTrip, EveryChannelSurvives) {
    const Frame f = sample_frame(true);
    PlyWriteOptions opts;
    opts.format = GetParam();
    expect_same(f, parse_ply(encode_ply(f, opts), "mem.ply"));
}

INSTANTIATE_TEST_SUITE_P(Formats, PlyRoundTrip,
                         ::testing::Values(PlyFormat::Ascii, PlyFormat::BinaryLittleEndian,
                                           PlyFormat::BinaryBigEndian));

TEST(Ply, WriteAndReadFileWithIntChannel) {
    test::ScratchDir dir;
    Frame f = sample_frame(false);
    PlyWriteOptions opts;
    opts.int_channels.push_back({"cluster", {0, 0, 1, 1, -1, 2, 2}});
    write_ply(dir / "a.ply", f, opts);
    const Frame r = read_ply(dir / "a.ply");
    const Attribute* c = r.attribute("cluster");
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->values, (std::vector<float>{0, 0, 1, 1, -1, 2, 2}));
}

// read_ply's `reuse` hands a spent frame's memory to the new one: whatever the spare held
// (more or fewer points, channels the new file lacks, other attributes, triangles), the frame
// read equals a fresh read of the same file, channel for channel.
TEST(Ply, ReusingASpentFrameReadsTheSameFrame) {
    test::ScratchDir dir;
    std::vector<Frame> shapes;
    shapes.push_back(sample_frame(true));
    Frame bare;  // positions only
    bare.positions = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
    shapes.push_back(bare);
    Frame other;  // more points, velocities and an attribute of another name
    for (int i = 0; i < 12; ++i) {
        other.positions.push_back({float(i), -float(i), 0.25f});
        other.velocities.push_back({0.5f, float(i * i), 1.0f});
    }
    std::vector<float> foo(12);
    for (int i = 0; i < 12; ++i) foo[size_t(i)] = 10.0f + float(i);
    other.set_attribute("foo", foo);
    shapes.push_back(other);
    shapes.push_back(Frame{});  // no vertices
    auto expect_identical = [](const Frame& a, const Frame& b, const std::string& what) {
        EXPECT_EQ(a.positions, b.positions) << what;
        EXPECT_EQ(a.velocities, b.velocities) << what;
        EXPECT_EQ(a.normals, b.normals) << what;
        EXPECT_EQ(a.ids, b.ids) << what;
        ASSERT_EQ(a.attributes.size(), b.attributes.size()) << what;
        for (size_t k = 0; k < a.attributes.size(); ++k) {
            EXPECT_EQ(a.attributes[k].name, b.attributes[k].name) << what;
            EXPECT_EQ(a.attributes[k].values, b.attributes[k].values) << what;
        }
        EXPECT_EQ(a.triangles, b.triangles) << what;
    };
    for (PlyFormat format : {PlyFormat::Ascii, PlyFormat::BinaryLittleEndian, PlyFormat::BinaryBigEndian}) {
        std::vector<std::string> paths;
        for (size_t i = 0; i < shapes.size(); ++i) {
            paths.push_back(dir / ("shape" + std::to_string(i) + ".ply"));
            write_ply(paths.back(), shapes[i], {format, {}});
        }
        for (size_t target = 0; target < paths.size(); ++target)
            for (size_t spare = 0; spare < paths.size(); ++spare) {
                const std::string what = "format " + std::to_string(int(format)) + ", shape " +
                                         std::to_string(target) + " into shape " + std::to_string(spare);
                expect_identical(read_ply(paths[target], read_ply(paths[spare])), read_ply(paths[target]), what);
            }
    }
}

TEST(Ply, AsciiAndBinaryAgree) {
    const Frame f = sample_frame(true);
    PlyWriteOptions ascii{PlyFormat::Ascii, {}};
    PlyWriteOptions le{PlyFormat::BinaryLittleEndian, {}};
    expect_same(parse_ply(encode_ply(f, ascii), "a.ply"), parse_ply(encode_ply(f, le), "b.ply"));
}

TEST(Ply, AnyNumericTypeAndPolygonFans) {
    const std::string text =
        "ply\nformat ascii 1.0\ncomment hand made\nelement vertex 4\n"
        "property double x\nproperty double y\nproperty double z\nproperty uchar red\n"
        "property short s\nproperty uint id\n"
        "element face 1\nproperty uchar flags\nproperty list uchar uint vertex_index\n"
        "element edge 1\nproperty int a\nproperty int b\nend_header\n"
        "0 0 0 255 -3 7\n1 0 0 0 4 8\n1 1 0 10 5 9\n0 1 0 20 6 10\n"
        "0 4 0 1 2 3\n0 1\n";
    const Frame f = parse_ply(text, "quad.ply");
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(f.ids, (std::vector<int64_t>{7, 8, 9, 10}));
    ASSERT_NE(f.attribute("red"), nullptr);
    EXPECT_EQ(f.attribute("red")->values[0], 255.0f);
    EXPECT_EQ(f.attribute("s")->values[0], -3.0f);
    ASSERT_EQ(f.triangles.size(), 2u);
    EXPECT_EQ(f.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(f.triangles[1], glm::uvec3(0, 2, 3));
    EXPECT_FALSE(f.has_velocities());
}

TEST(Ply, TruncatedBinaryNamesCounts) {
    Frame f;
    for (int i = 0; i < 50; ++i) f.positions.push_back({float(i), 0, 0});
    std::string bytes = encode_ply(f);
    bytes.resize(bytes.size() - 12 * 19 - 5);  // drop 19 whole vertices and part of one more
    test::expect_error([&] { parse_ply(bytes, "water.0042.ply"); },
                       {"water.0042.ply", "header declares 50 vertices, file ends after 30"});
}

TEST(Ply, TruncatedAsciiNamesCounts) {
    const std::string text =
        "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
        "end_header\n0 0 0\n1 1 1\n2 2";
    test::expect_error([&] { parse_ply(text, "t.ply"); }, {"t.ply", "declares 5 vertices, file ends after 2"});
}

TEST(Ply, TruncatedFaces) {
    Frame f = sample_frame(true);
    std::string bytes = encode_ply(f);
    bytes.resize(bytes.size() - 13);
    test::expect_error([&] { parse_ply(bytes, "m.ply"); }, {"m.ply", "declares 3 faces, file ends after 2"});
}

TEST(Ply, HugeDeclaredCountIsAnErrorNotAnAllocation) {
    const std::string text =
        "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000000\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n";
    test::expect_error([&] { parse_ply(text, "big.ply"); }, {"declares 4000000000000 vertices"});
}

TEST(Ply, MalformedHeaders) {
    test::expect_error([] { parse_ply("PLY\n", "a.ply"); }, {"a.ply", "not a PLY file"});
    test::expect_error([] { parse_ply("ply\nformat binary_middle_endian 1.0\nend_header\n", "b.ply"); },
                       {"b.ply", "unknown PLY format 'binary_middle_endian'"});
    test::expect_error(
        [] {
            parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\n"
                      "property float y\nproperty float z\nend_header\n1 0 0 0\n",
                      "c.ply");
        },
        {"c.ply", "vertex property 'x' is a list; expected a scalar"});
    test::expect_error([] { parse_ply("ply\nformat ascii 1.0\nelement vertex 1\n", "d.ply"); },
                       {"d.ply", "no end_header"});
    test::expect_error(
        [] { parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty quux x\nend_header\n", "e.ply"); },
        {"e.ply", "header line 4", "unknown property type 'quux'"});
    test::expect_error(
        [] {
            parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                      "end_header\n0 0\n",
                      "f.ply");
        },
        {"f.ply", "lacks x, y or z"});
    test::expect_error(
        [] {
            parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                      "property float z\nend_header\n0 zero 0\n",
                      "g.ply");
        },
        {"g.ply", "line 8", "cannot read 'zero' as a number"});
}

TEST(Ply, FaceIndexOutOfRange) {
    const std::string text =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n";
    test::expect_error([&] { parse_ply(text, "h.ply"); }, {"h.ply", "face 0 indexes a vertex past 3"});
}

TEST(Ply, NonFinitePositionIsRejected) {
    const std::string text =
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
        "end_header\nnan 0 0\n";
    test::expect_error([&] { parse_ply(text, "n.ply"); }, {"n.ply", "point 0 has a non-finite position"});
}

// Found by the ply fuzzer: an id property stored as a float far beyond int64 was converted
// without a check (undefined behaviour).
TEST(Ply, FloatIdMustBeAnInteger) {
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
        "property float id\nend_header\n";
    EXPECT_EQ(parse_ply(head + "0 0 0 42\n", "i.ply").ids.at(0), 42);
    test::expect_error([&] { parse_ply(head + "0 0 0 7.4e31\n", "i.ply"); },
                       {"i.ply", "vertex 0: id is not an integer"});
    test::expect_error([&] { parse_ply(head + "0 0 0 2.5\n", "i.ply"); },
                       {"i.ply", "vertex 0: id is not an integer"});
    test::expect_error([&] { parse_ply(head + "0 0 0 nan\n", "i.ply"); },
                       {"i.ply", "vertex 0: id is not an integer"});
}

/// Appends `v` to `out` in little (big = false) or big endian byte order.
template <typename T>
void put_value(std::string& out, T v, bool big) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big == (std::endian::native == std::endian::little)) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
}

std::string binary_head(bool big, int vertices, const std::string& properties) {
    return std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
           " 1.0\nelement vertex " + std::to_string(vertices) + "\n" + properties + "end_header\n";
}

class PlyBinary : public ::testing::TestWithParam<bool> {};  // big endian?

TEST_P(PlyBinary, EveryPropertyTypeInBothByteOrders) {
    const bool big = GetParam();
    std::string bytes = binary_head(
        big, 3,
        "property double x\nproperty float y\nproperty short z\nproperty uchar red\n"
        "property uint id\nproperty char s\nproperty ushort u\nproperty int w\n"
        "property float vx\nproperty float vy\nproperty float vz\n");
    for (int i = 0; i < 3; ++i) {
        put_value<double>(bytes, 0.5 + i, big);
        put_value<float>(bytes, -1.25f * float(i), big);
        put_value<int16_t>(bytes, int16_t(-300 + i), big);
        put_value<uint8_t>(bytes, uint8_t(250 + i), big);
        put_value<uint32_t>(bytes, 4000000000u + uint32_t(i), big);
        put_value<int8_t>(bytes, int8_t(-100 - i), big);
        put_value<uint16_t>(bytes, uint16_t(65000 + i), big);
        put_value<int32_t>(bytes, -2000000 * (i + 1), big);
        put_value<float>(bytes, 1.0f, big);
        put_value<float>(bytes, float(i), big);
        put_value<float>(bytes, -2.0f, big);
    }
    const Frame f = parse_ply(bytes, "types.ply");
    ASSERT_EQ(f.size(), 3u);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(f.positions[i], glm::vec3(0.5f + float(i), -1.25f * float(i), float(-300 + i))) << i;
        EXPECT_EQ(f.velocities[i], glm::vec3(1.0f, float(i), -2.0f)) << i;
        EXPECT_EQ(f.ids[i], 4000000000ll + i) << i;
        EXPECT_EQ(f.attribute("red")->values[i], float(250 + i)) << i;
        EXPECT_EQ(f.attribute("s")->values[i], float(-100 - i)) << i;
        EXPECT_EQ(f.attribute("u")->values[i], float(65000 + i)) << i;
        EXPECT_EQ(f.attribute("w")->values[i], float(-2000000 * (i + 1))) << i;
    }
}

TEST_P(PlyBinary, RowsPastOneCopyBlockRoundTrip) {
    Frame f;
    for (int i = 0; i < 5003; ++i) {
        f.positions.push_back({0.001f * float(i), std::sin(float(i)), -float(i % 17)});
        f.velocities.push_back({float(i % 5), 0.5f, -0.25f * float(i)});
        f.normals.push_back({0.0f, 0.0f, 1.0f});
        f.ids.push_back(int64_t(i) * 7 - 300);
    }
    f.set_attribute("age", std::vector<float>(5003, 1.5f));
    PlyWriteOptions opts;
    opts.format = GetParam() ? PlyFormat::BinaryBigEndian : PlyFormat::BinaryLittleEndian;
    expect_same(f, parse_ply(encode_ply(f, opts), "big.ply"));
}

TEST_P(PlyBinary, FloatIdMustBeAnIntegerAndNamesTheVertex) {
    const bool big = GetParam();
    for (const double bad : {2.5, 7.4e31, std::numeric_limits<double>::quiet_NaN()}) {
        std::string bytes = binary_head(big, 4,
                                        "property float x\nproperty float y\nproperty float z\n"
                                        "property double id\n");
        for (int i = 0; i < 4; ++i) {
            for (int k = 0; k < 3; ++k) put_value<float>(bytes, float(i), big);
            put_value<double>(bytes, i == 2 ? bad : double(i), big);
        }
        test::expect_error([&] { parse_ply(bytes, "i.ply"); }, {"i.ply", "vertex 2: id is not an integer"});
    }
}

TEST_P(PlyBinary, NonFinitePositionIsRejected) {
    const bool big = GetParam();
    std::string bytes = binary_head(big, 2, "property float x\nproperty float y\nproperty float z\n");
    for (float v : {0.0f, 1.0f, 2.0f, 3.0f, std::numeric_limits<float>::infinity(), 5.0f})
        put_value<float>(bytes, v, big);
    test::expect_error([&] { parse_ply(bytes, "n.ply"); }, {"n.ply", "point 1 has a non-finite position"});
}

// Found by the ply fuzzer: 'end_header' ended by a vertical tab took the binary body for the
// rest of its line, and a last line without a newline put the body past the end of the file.
TEST(Ply, EndHeaderAloneOnItsLineAndBodyInsideTheFile) {
    const std::string head =
        "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "property float z\n";
    test::expect_error([&] { parse_ply(head + "end_header\x0b" + std::string(12, '\0'), "t.ply"); },
                       {"t.ply", "header line 7", "end_header must be alone on its line"});
    test::expect_error([&] { parse_ply(head + "end_header", "t.ply"); },
                       {"t.ply", "header declares 1 vertices, file ends after 0"});
}

// Found by the ply fuzzer: a binary vertex element of 0 rows offset pointers into empty vectors.
TEST_P(PlyBinary, NoVerticesIsAnEmptyFrame) {
    const std::string head = std::string("ply\nformat ") +
                             (GetParam() ? "binary_big_endian" : "binary_little_endian") +
                             " 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                             "property float z\nproperty float vx\nproperty float vy\nproperty float vz\n"
                             "property int id\nproperty float temperature\nend_header\n";
    const Frame f = parse_ply(head, "empty.ply");
    EXPECT_EQ(f.size(), 0u);
    test::expect_error([&] { parse_ply(std::string(head).replace(head.find("vertex 0"), 8, "vertex 2"), "short.ply"); },
                       {"short.ply", "header declares 2 vertices"});
}

// Found by the ply fuzzer in CI: an unknown element of 44,444,444,444 rows with no properties
// was skipped one empty row at a time and never finished.
TEST_P(PlyBinary, UnknownElementsAreSkippedWholeOrReportedShort) {
    const std::string format = GetParam() ? "binary_big_endian" : "binary_little_endian";
    const std::string vertex =
        "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
    const std::string body(12, '\0');
    const Frame empty_rows = parse_ply("ply\nformat " + format + " 1.0\n" + vertex +
                                           "element fece 44444444444\nend_header\n" + body,
                                       "fece.ply");
    EXPECT_EQ(empty_rows.size(), 1u);
    // Rows of scalars before the vertices are skipped in one step; the vertices after them read.
    const Frame skipped = parse_ply("ply\nformat " + format + " 1.0\nelement note 3\n"
                                    "property uchar a\nproperty short b\n" + vertex +
                                    "end_header\n" + std::string(9, '\x7f') + body,
                                    "note.ply");
    EXPECT_EQ(skipped.size(), 1u);
    test::expect_error([&] { parse_ply("ply\nformat " + format + " 1.0\n" + vertex +
                                           "element note 44444444444\nproperty uchar a\n"
                                           "end_header\n" + body + "abc",
                                       "note.ply"); },
                       {"note.ply", "header declares 44444444444 notes, file ends after 3"});
}

INSTANTIATE_TEST_SUITE_P(ByteOrders, PlyBinary, ::testing::Values(false, true));

TEST(Ply, NonFiniteFaceCountOrIndexIsAnError) {
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list float float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
    test::expect_error([&] { parse_ply(head + "nan 0 1 2\n", "f.ply"); }, {"f.ply"});
    // A float count type is refused by the header, so a NaN index needs an integer count.
    const std::string int_count_head =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
    test::expect_error([&] { parse_ply(int_count_head + "3 0 nan 2\n", "f.ply"); },
                       {"f.ply", "face 0 has a vertex index out of range"});
    test::expect_error([&] { parse_ply(int_count_head + "nan 0 1 2\n", "f.ply"); },
                       {"f.ply", "declares 1 faces, file ends after 0"});
}

TEST(Ply, MissingFileIsNamed) {
    test::expect_error([] { read_ply("/nonexistent/x.ply"); }, {"/nonexistent/x.ply", "no such file"});
}

}  // namespace
}  // namespace mstamp::core
