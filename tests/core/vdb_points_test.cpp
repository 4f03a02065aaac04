// OpenVDB PointDataGrid reader: Houdini-style attributes written by OpenVDB itself, read back.
#include "core/io/vdb_points.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>

#include "core/io/frame_reader.h"
#include "core/io/sequence.h"
#include "tests/test_util.h"
#include "tests/vdb_writer.h"

namespace mstamp::core {
namespace {

test::VdbPoints random_points(size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-2.0f, 2.0f);
    test::VdbPoints in;
    for (size_t i = 0; i < n; ++i) {
        in.P.push_back({u(rng), u(rng), u(rng)});
        in.id.push_back(int32_t(7 * i + 3));
        in.v.push_back({u(rng), 2.0f * u(rng), -u(rng)});
        in.age.push_back(0.125f * float(i));
        in.pscale.push_back(0.01f * float(i % 10) + 0.05f);
        in.Cd.push_back({float(i % 3) * 0.5f, 1.0f, 0.25f});
        const openvdb::Vec3f n(u(rng), u(rng), 1.0f);
        in.N.push_back(n / n.length());
        in.splash_group.push_back(int32_t(i % 2));
    }
    return in;
}

/// Index of each id in the frame (points come back in tree order, not input order).
std::map<int64_t, size_t> by_id(const Frame& f) {
    std::map<int64_t, size_t> m;
    for (size_t i = 0; i < f.size(); ++i) m[f.ids[i]] = i;
    return m;
}

TEST(VdbPoints, HoudiniStyleAttributesRoundTrip) {
    test::ScratchDir dir;
    const test::VdbPoints in = random_points(300, 1);
    test::write_point_vdb(dir / "water.0001.vdb", in);

    const Frame f = read_frame_file(dir / "water.0001.vdb");
    ASSERT_EQ(f.size(), in.P.size());
    ASSERT_TRUE(f.has_ids());
    ASSERT_TRUE(f.has_velocities());
    ASSERT_TRUE(f.has_normals());
    std::vector<std::string> names;
    for (const Attribute& a : f.attributes) names.push_back(a.name);
    // Groups are not attributes; vectors split into components; P, v, N and id are channels.
    EXPECT_EQ(names, (std::vector<std::string>{"age", "pscale", "Cd.x", "Cd.y", "Cd.z"}));

    const auto index = by_id(f);
    ASSERT_EQ(index.size(), in.P.size());
    const float position_tolerance =
        float(in.voxel_size) / 30000.0f;  // 16-bit fixed point per voxel
    for (size_t k = 0; k < in.P.size(); ++k) {
        const auto it = index.find(in.id[k]);
        ASSERT_NE(it, index.end()) << "id " << in.id[k];
        const size_t i = it->second;
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(f.positions[i][c], in.P[k][c], position_tolerance) << k;
            // Velocities were stored as half floats: 11 significant bits.
            EXPECT_NEAR(f.velocities[i][c], in.v[k][c], std::abs(in.v[k][c]) / 1024.0f + 1e-6f)
                << k;
        }
        EXPECT_EQ(f.attribute("age")->values[i], in.age[k]);
        EXPECT_NEAR(f.attribute("pscale")->values[i], in.pscale[k], in.pscale[k] / 1024.0f);
        EXPECT_EQ(f.attribute("Cd.x")->values[i], in.Cd[k].x());
        EXPECT_EQ(f.attribute("Cd.y")->values[i], in.Cd[k].y());
        EXPECT_EQ(f.attribute("Cd.z")->values[i], in.Cd[k].z());
        // Unit vectors were stored in 16 bits (UnitVecCodec: 126 levels across an octant, about
        // 0.7 degrees a step); rounding at a level boundary may cost one more step.
        const openvdb::Vec3f n(f.normals[i].x, f.normals[i].y, f.normals[i].z);
        EXPECT_GT(n.dot(in.N[k]), std::cos(2.5f * float(M_PI) / 180.0f)) << k;
    }
}

TEST(VdbPoints, SixtyFourBitIdsStayExact) {
    test::ScratchDir dir;
    test::VdbPoints in;
    in.P = {{0, 0, 0}, {1, 2, 3}, {-5, 0.5f, 9}};
    in.id64 = {(int64_t(1) << 40) + 1, (int64_t(1) << 40) + 2, -7};
    in.voxel_size = 1.0;
    test::write_point_vdb(dir / "p.vdb", in);
    const Frame f = read_vdb_points(dir / "p.vdb");
    ASSERT_EQ(f.size(), 3u);
    std::vector<int64_t> ids = f.ids;
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(ids, (std::vector<int64_t>{-7, (int64_t(1) << 40) + 1, (int64_t(1) << 40) + 2}));
    EXPECT_FALSE(f.has_velocities());
    EXPECT_TRUE(f.attributes.empty());
}

TEST(VdbPoints, SequenceDerivesVelocitiesThroughIds) {
    // Two frames of the same points moving by (0.1, 0, 0) per frame, stored in different orders.
    test::ScratchDir dir;
    test::VdbPoints a = random_points(50, 2);
    a.v.clear();
    test::VdbPoints b = a;
    for (auto& p : b.P) p += openvdb::Vec3f(0.1f, 0.0f, 0.0f);
    test::write_point_vdb(dir / "pts.0001.vdb", a);
    test::write_point_vdb(dir / "pts.0002.vdb", b);
    Sequence seq = Sequence::open(dir / "pts.####.vdb", {.fps = 10.0});
    EXPECT_EQ(seq.first_frame(), 1);
    EXPECT_EQ(seq.last_frame(), 2);
    const Frame f = seq.frame(2);
    ASSERT_EQ(f.size(), 50u);
    for (const glm::vec3& v : f.velocities) {
        EXPECT_NEAR(v.x, 1.0f, 1e-3f);
        EXPECT_NEAR(v.y, 0.0f, 1e-3f);
    }
}

TEST(VdbPoints, GridListComesFromMetadata) {
    test::ScratchDir dir;
    test::write_vdb(dir / "both.vdb", {test::make_point_grid(random_points(5, 3)), [] {
                                           auto g = openvdb::FloatGrid::create();
                                           g->setName("density");
                                           return g;
                                       }()});
    std::map<std::string, std::pair<std::string, bool>> grids;
    for (const VdbGridSummary& g : list_vdb_grids(dir / "both.vdb"))
        grids[g.name] = {g.value_type, g.is_points};
    EXPECT_EQ(grids, (std::map<std::string, std::pair<std::string, bool>>{
                         {"points", {"ptdataidx32", true}}, {"density", {"float", false}}}));
    EXPECT_EQ(read_vdb_points(dir / "both.vdb").size(), 5u);
}

TEST(VdbPoints, EmptyPointGridGivesAnEmptyFrame) {
    test::ScratchDir dir;
    test::write_point_vdb(dir / "empty.vdb", {});
    EXPECT_EQ(read_vdb_points(dir / "empty.vdb").size(), 0u);
}

TEST(VdbPoints, LeafWithMoreValuesThanPointsIsAnError) {
    // Build a grid, then give one leaf an `age` array longer than its point count, as a corrupt
    // file would; the reader must refuse it rather than write past its buffers.
    test::ScratchDir dir;
    test::VdbPoints in = random_points(40, 5);
    auto grid = test::make_point_grid(in);
    auto leaf = grid->tree().beginLeaf();
    ASSERT_TRUE(leaf);
    auto* set = new openvdb::points::AttributeSet(leaf->attributeSet());
    set->replace("age",
                 openvdb::points::TypedAttributeArray<float>::create(leaf->pointCount() + 7));
    leaf->replaceAttributeSet(set, /*allowMismatchingDescriptors=*/true);
    test::write_vdb(dir / "bad_leaf.vdb", {grid});
    test::expect_error([&] { read_vdb_points(dir / "bad_leaf.vdb"); },
                       {"bad_leaf.vdb: corrupt points leaf at (", "attribute 'age' has"});
}

TEST(VdbPoints, BadInputNamesTheFile) {
    test::ScratchDir dir;
    test::write_density_vdb(dir / "smoke.vdb");
    test::expect_error([&] { read_frame_file(dir / "smoke.vdb"); },
                       {"smoke.vdb: no PointDataGrid in the file (grids: density (float))"});
    test::expect_error([&] { read_frame_file(dir / "missing.vdb"); },
                       {"missing.vdb: no such file"});
    test::write_text(dir / "junk.vdb", "this is not a vdb file at all, just text\n");
    test::expect_error([&] { read_frame_file(dir / "junk.vdb"); },
                       {"junk.vdb: cannot read VDB file"});
    test::expect_error([&] { list_vdb_grids(dir / "junk.vdb"); },
                       {"junk.vdb: cannot read VDB file"});

    // Truncated in the middle of the point data.
    test::write_point_vdb(dir / "full.vdb", random_points(2000, 4));
    const std::string bytes = [&] {
        std::ifstream in(dir / "full.vdb", std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }();
    // Every cut must fail loudly: some only show as the stream ending early, never as a
    // silently shorter frame.
    for (int percent = 2; percent < 100; percent += 4) {
        test::write_text(dir / "cut.vdb", bytes.substr(0, bytes.size() * size_t(percent) / 100));
        SCOPED_TRACE(percent);
        test::expect_error([&] { read_frame_file(dir / "cut.vdb"); }, {"cut.vdb: "});
        test::expect_error([&] { list_vdb_grids(dir / "cut.vdb"); }, {"cut.vdb: "});
    }
    // Fine-grained: every cut point in the first 600 bytes (header, metadata, descriptors,
    // attribute headers), each must be an error, never an abort.
    for (size_t cut = 0; cut < std::min<size_t>(600, bytes.size()); cut += 3) {
        test::write_text(dir / "cut.vdb", bytes.substr(0, cut));
        SCOPED_TRACE(cut);
        test::expect_error([&] { read_frame_file(dir / "cut.vdb"); }, {"cut.vdb: "});
        test::expect_error([&] { list_vdb_grids(dir / "cut.vdb"); }, {"cut.vdb: "});
    }
}

}  // namespace
}  // namespace mstamp::core
