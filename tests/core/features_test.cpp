// Feature extraction: standard columns, streamed age, normals and curvature, subsets, errors.
#include "core/features.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/test_meshes.h"
#include "tests/test_util.h"

namespace mstamp::core {
namespace {

Frame particles(int frame, std::vector<int64_t> ids) {
    Frame f;
    f.frame = frame;
    for (size_t i = 0; i < ids.size(); ++i) {
        f.positions.push_back({float(i), 2.0f * float(i), -float(i)});
        f.velocities.push_back({3.0f, 4.0f * float(i), 0.0f});
    }
    f.ids = std::move(ids);
    return f;
}

std::vector<std::string> column_names(const FeatureTable& t) {
    std::vector<std::string> names;
    for (const Attribute& c : t.columns) names.push_back(c.name);
    return names;
}

TEST(Features, ParticleColumns) {
    Frame f = particles(12, {5, 6, 7});
    f.set_attribute("temperature", {300, 310, 320});
    FeatureExtractor fx(24.0);
    const FeatureTable t = fx.extract(f);
    EXPECT_EQ(t.frame, 12);
    EXPECT_DOUBLE_EQ(t.time_seconds, 0.5);
    EXPECT_EQ(t.point_count, 3u);
    // No curvature for particles; attributes follow the standard features.
    EXPECT_EQ(column_names(t),
              (std::vector<std::string>{"P.x", "P.y", "P.z", "V.x", "V.y", "V.z", "speed", "N.x",
                                        "N.y", "N.z", "frame", "time", "age", "id", "temperature"}));
    EXPECT_EQ(t.find("id")->values, (std::vector<float>{5, 6, 7}));
    EXPECT_EQ(t.find("P.y")->values, (std::vector<float>{0, 2, 4}));
    EXPECT_EQ(t.find("P.z")->values, (std::vector<float>{0, -1, -2}));
    EXPECT_EQ(t.find("V.y")->values, (std::vector<float>{0, 4, 8}));
    EXPECT_EQ(t.find("speed")->values, (std::vector<float>{3, 5, std::sqrt(73.0f)}));
    EXPECT_EQ(t.find("N.z")->values, (std::vector<float>{0, 0, 0}));  // particles without normals
    EXPECT_EQ(t.find("frame")->values, (std::vector<float>{12, 12, 12}));
    EXPECT_EQ(t.find("time")->values, (std::vector<float>{0.5f, 0.5f, 0.5f}));
    EXPECT_EQ(t.find("temperature")->values, (std::vector<float>{300, 310, 320}));
}

// Dense ids live in a vector, others (negative, huge, far past the ids seen so far) in a map;
// an id first kept in the map keeps its birth once the vector has grown past it.
TEST(Features, AgeOfSparseNegativeAndHugeIdsAlike) {
    FeatureExtractor fx(24.0, {"age"});
    EXPECT_EQ(fx.extract(particles(1, {100000, -5, int64_t(1) << 40, 0})).find("age")->values,
              (std::vector<float>{0, 0, 0, 0}));
    std::vector<int64_t> many;
    for (int64_t i = 0; i < 60000; ++i) many.push_back(i);  // grows the vector past 100000
    fx.extract(particles(2, many));
    // 100001 is new and grows the vector past 100000, which the map holds.
    EXPECT_EQ(fx.extract(particles(5, {100001, 100000, -5, int64_t(1) << 40, 0, 59999})).find("age")->values,
              (std::vector<float>{0, 4, 4, 4, 4, 3}));
}

// A spent table's columns lend their memory, never their values: the same columns as
// without one, whether the spent columns are longer, shorter or fewer than the new ones,
// and the memory of a column long enough is the one used.
TEST(Features, ReusingASpentTableGivesTheSameColumns) {
    const std::vector<std::string> names = {"speed", "age", "P.y", "frame", "temperature", "V.x"};
    Frame big = particles(3, {4, 5, 6, 7, 8});
    big.set_attribute("temperature", {1, 2, 3, 4, 5});
    Frame small = particles(4, {5, 9});
    small.set_attribute("temperature", {7, 8});
    FeatureExtractor fresh(24.0, names), reusing(24.0, names);
    int frame = 3;
    for (const Frame* f : {&big, &small, &big}) {
        Frame g = *f;
        g.frame = frame++;
        const FeatureTable expected = fresh.extract(g);
        FeatureTable spent;
        for (int k = 0; k < (f == &small ? 6 : 3); ++k)  // all six columns, or only three
            spent.columns.push_back({"stale", std::vector<float>(f == &small ? 9 : 2, -1.0f)});
        const float* long_enough = spent.columns.back().values.data();
        const FeatureTable got = reusing.extract(g, "", std::move(spent));
        ASSERT_EQ(column_names(got), column_names(expected));
        for (size_t c = 0; c < got.columns.size(); ++c)
            EXPECT_EQ(got.columns[c].values, expected.columns[c].values) << got.columns[c].name;
        if (f == &small) EXPECT_EQ(got.columns.front().values.data(), long_enough);
    }
}

TEST(Features, AgeCountsFramesSinceAnIdFirstAppeared) {
    FeatureExtractor fx(24.0, {"age"});
    EXPECT_EQ(fx.extract(particles(10, {1, 2})).find("age")->values, (std::vector<float>{0, 0}));
    EXPECT_EQ(fx.extract(particles(11, {2, 3})).find("age")->values, (std::vector<float>{1, 0}));
    // A gap in the frames still counts frame numbers; a returning id keeps its first birth.
    EXPECT_EQ(fx.extract(particles(13, {1, 3, 4})).find("age")->values,
              (std::vector<float>{3, 2, 0}));
}

TEST(Features, AgeAttributeWins) {
    Frame f = particles(4, {1, 2});
    f.set_attribute("age", {0.5f, 2.25f});
    FeatureExtractor fx(24.0, {"age"});
    EXPECT_EQ(fx.extract(f).find("age")->values, (std::vector<float>{0.5f, 2.25f}));
    FeatureExtractor all(24.0);
    const FeatureTable t = all.extract(f);
    const std::vector<std::string> names = column_names(t);
    EXPECT_EQ(std::count(names.begin(), names.end(), std::string("age")), 1);
    EXPECT_EQ(t.find("age")->values, (std::vector<float>{0.5f, 2.25f}));
}

TEST(Features, AgeWithoutIdsCountsFromTheFirstFrameFed) {
    FeatureExtractor fx(24.0, {"age"});
    Frame f;
    f.positions = {{0, 0, 0}, {1, 0, 0}};
    f.frame = 3;
    EXPECT_EQ(fx.extract(f).find("age")->values, (std::vector<float>{0, 0}));
    f.frame = 7;
    EXPECT_EQ(fx.extract(f).find("age")->values, (std::vector<float>{4, 4}));
}

TEST(Features, SubsetComputesOnlyWhatIsAsked) {
    FeatureExtractor fx(30.0, {"speed", "P.y", "speed"});
    const FeatureTable t = fx.extract(particles(1, {1, 2, 3}));
    EXPECT_EQ(column_names(t), (std::vector<std::string>{"speed", "P.y"}));
}

TEST(Features, MeshNormalsAndCurvature) {
    const float r = 1.25f;
    const test::Mesh m = test::icosphere(r, 3);
    Frame f;
    f.frame = 1;
    f.positions = m.positions;
    f.triangles = m.triangles;
    FeatureExtractor fx(24.0, {"curvature", "N.x", "N.y", "N.z"});
    const FeatureTable t = fx.extract(f);
    for (size_t i = 0; i < f.size(); ++i) {
        EXPECT_NEAR(t.find("curvature")->values[i], 1.0f / r, 0.02f / r) << i;
        const glm::vec3 n(t.find("N.x")->values[i], t.find("N.y")->values[i],
                          t.find("N.z")->values[i]);
        EXPECT_GT(glm::dot(n, glm::normalize(f.positions[i])), 0.999f) << i;
    }
    // Without a request, a mesh lists curvature too.
    FeatureExtractor all(24.0);
    f.frame = 2;
    f.velocities.assign(f.size(), glm::vec3(0.0f));
    EXPECT_NE(all.extract(f).find("curvature"), nullptr);
}

TEST(Features, FileNormalsAreUsedAsGiven) {
    const test::Mesh m = test::grid(3, 3, 1.0f);
    Frame f;
    f.positions = m.positions;
    f.triangles = m.triangles;
    f.normals.assign(f.size(), glm::vec3(1, 0, 0));
    FeatureExtractor fx(24.0, {"N.x", "N.z"});
    const FeatureTable t = fx.extract(f);
    EXPECT_EQ(t.find("N.x")->values, std::vector<float>(9, 1.0f));
    EXPECT_EQ(t.find("N.z")->values, std::vector<float>(9, 0.0f));
}

TEST(Features, ErrorsNameTheFrameAndFeature) {
    FeatureExtractor fx(24.0, {"P.w"});
    test::expect_error([&] { fx.extract(particles(1, {1}), "water.0001.ply"); },
                       {"water.0001.ply: unknown feature 'P.w' (known: P.x, P.y"});
    FeatureExtractor curv(24.0, {"curvature"});
    test::expect_error([&] { curv.extract(particles(1, {1}), "water.0001.ply"); },
                       {"water.0001.ply: feature 'curvature' needs a mesh"});
    FeatureExtractor speed(24.0, {"speed"});
    Frame still;
    still.positions = {{0, 0, 0}};
    test::expect_error([&] { speed.extract(still, "a.ply"); },
                       {"a.ply: feature 'speed' needs velocities"});
    FeatureExtractor ids(24.0, {"id"});
    test::expect_error([&] { ids.extract(still, "c.obj"); }, {"c.obj: feature 'id' needs ids"});
    FeatureExtractor order(24.0, {"P.x"});
    order.extract(particles(5, {1}));
    test::expect_error([&] { order.extract(particles(4, {1}), "b.ply"); },
                       {"b.ply: frame 4 fed after frame 5"});
    test::expect_error([] { FeatureExtractor bad(0.0); }, {"fps must be > 0"});
}

TEST(Features, StandardNames) {
    EXPECT_TRUE(is_standard_feature("curvature"));
    EXPECT_TRUE(is_standard_feature("V.z"));
    EXPECT_FALSE(is_standard_feature("temperature"));
    EXPECT_EQ(standard_feature_names().size(), 15u);
}

}  // namespace
}  // namespace mstamp::core
