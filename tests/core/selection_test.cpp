// Selection rules: JSON and compact forms select exactly the expected points; errors are located.
#include "core/selection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/test_util.h"

namespace mstamp::core {
namespace {

/// Ten points: P.y = 0, 0.1, ..., 0.9; speed = 0..9; frame 12; tag 1 on even points.
FeatureTable table() {
    FeatureTable t;
    t.frame = 12;
    t.point_count = 10;
    Attribute py{"P.y", {}}, speed{"speed", {}}, frame{"frame", {}}, tag{"tag", {}};
    for (int i = 0; i < 10; ++i) {
        py.values.push_back(0.1f * float(i));
        speed.values.push_back(float(i));
        frame.values.push_back(12.0f);
        tag.values.push_back(i % 2 == 0 ? 1.0f : 0.0f);
    }
    t.columns = {py, speed, frame, tag};
    return t;
}

/// The indices a mask selects.
std::vector<int> picked(const std::vector<uint8_t>& mask) {
    std::vector<int> out;
    for (size_t i = 0; i < mask.size(); ++i)
        if (mask[i]) out.push_back(int(i));
    return out;
}

std::vector<int> select_json(const std::string& json) {
    return picked(evaluate_rule(parse_rule_json(json, "scene.json", "/select"), table()));
}

std::vector<int> select_compact(const std::string& text) {
    return picked(evaluate_rule(parse_rule(text), table()));
}

using V = std::vector<int>;

TEST(Selection, EachComparison) {
    EXPECT_EQ(select_json(R"({"feature": "speed", "lt": 3})"), (V{0, 1, 2}));
    EXPECT_EQ(select_json(R"({"feature": "speed", "le": 3})"), (V{0, 1, 2, 3}));
    EXPECT_EQ(select_json(R"({"feature": "speed", "gt": 7})"), (V{8, 9}));
    EXPECT_EQ(select_json(R"({"feature": "speed", "ge": 7})"), (V{7, 8, 9}));
    EXPECT_EQ(select_json(R"({"feature": "speed", "eq": 4})"), (V{4}));
    EXPECT_EQ(select_json(R"({"feature": "tag", "ne": 1})"), (V{1, 3, 5, 7, 9}));
    EXPECT_EQ(select_json(R"({"feature": "speed", "in": [2, 5]})"), (V{2, 3, 4, 5}));
    // Thresholds compare as the column's float: P.y written 0.4 equals the rule's 0.4.
    EXPECT_EQ(select_json(R"({"feature": "P.y", "gt": 0.4})"), (V{5, 6, 7, 8, 9}));
    EXPECT_EQ(select_json(R"({"feature": "P.y", "eq": 0.3})"), (V{3}));
    // Several ops in one object must all hold.
    EXPECT_EQ(select_json(R"({"feature": "speed", "gt": 2, "lt": 6})"), (V{3, 4, 5}));
}

TEST(Selection, Combinations) {
    EXPECT_EQ(
        select_json(R"({"all": [{"feature": "P.y", "gt": 0.4}, {"feature": "frame", "ge": 10}]})"),
        (V{5, 6, 7, 8, 9}));
    EXPECT_EQ(
        select_json(R"({"all": [{"feature": "P.y", "gt": 0.4}, {"feature": "frame", "ge": 13}]})"),
        (V{}));
    EXPECT_EQ(
        select_json(R"({"any": [{"feature": "speed", "lt": 2}, {"feature": "speed", "gt": 7}]})"),
        (V{0, 1, 8, 9}));
    EXPECT_EQ(select_json(R"({"not": {"feature": "tag", "eq": 1}})"), (V{1, 3, 5, 7, 9}));
    EXPECT_EQ(select_json(R"(
        // comments are allowed, as in scene files
        {"all": [{"feature": "tag", "eq": 1},
                 {"any": [{"feature": "speed", "le": 2}, {"not": {"feature": "P.y", "lt": 0.75}}]},
                 {"not": {"all": [{"feature": "speed", "eq": 0}]}}]})"),
              (V{2, 8}));
    EXPECT_EQ(select_json(R"({"all": []})"), (V{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
    EXPECT_EQ(select_json(R"({"any": []})"), (V{}));
}

TEST(Selection, CompactFormMatchesJson) {
    EXPECT_EQ(select_compact("P.y>0.4,speed<=7"), (V{5, 6, 7}));
    EXPECT_EQ(select_compact(" P.y > 0.4 , speed <= 7 "), (V{5, 6, 7}));
    EXPECT_EQ(select_compact("speed<2|speed>=8,tag=1"), (V{0, 8}));
    EXPECT_EQ(select_compact("speed in 2..4"), (V{2, 3, 4}));
    EXPECT_EQ(select_compact("speed in -1..1.5e0"), (V{0, 1}));
    EXPECT_EQ(select_compact("!tag==1,speed!=3"), (V{1, 5, 7, 9}));
    EXPECT_EQ(select_compact("speed>=+8"), (V{8, 9}));
    EXPECT_EQ(select_compact(R"({"feature": "speed", "lt": 1})"), (V{0}));
    EXPECT_EQ(rule_features(parse_rule("speed<2|P.y>0.1,tag=1,speed>0")),
              (std::vector<std::string>{"speed", "P.y", "tag"}));
}

TEST(Selection, NaNIsNeverInsideAComparison) {
    FeatureTable t;
    t.point_count = 2;
    t.columns = {{"x", {std::numeric_limits<float>::quiet_NaN(), 1.0f}}};
    EXPECT_EQ(picked(evaluate_rule(parse_rule("x<5"), t)), (V{1}));
    EXPECT_EQ(picked(evaluate_rule(parse_rule("x>=-5"), t)), (V{1}));
    EXPECT_EQ(picked(evaluate_rule(parse_rule("x in 0..5"), t)), (V{1}));
    EXPECT_EQ(picked(evaluate_rule(parse_rule("x!=1"), t)), (V{0}));
}

TEST(Selection, ScoresThreshold) {
    const std::vector<float> scores = {0.1f, 0.5f, 0.9f, std::numeric_limits<float>::quiet_NaN(),
                                       0.49f};
    EXPECT_EQ(picked(select_by_score(scores, 0.5)), (V{1, 2}));
    EXPECT_EQ(selected_count(select_by_score(scores, 0.0)), 4u);
}

TEST(Selection, JsonErrorsCarryThePointer) {
    auto bad = [](const std::string& json, const std::string& expected) {
        test::expect_error([&] { parse_rule_json(json, "scene.json", "/layers/0/select"); },
                           {expected});
    };
    bad(R"({"feature": "P.y", "gte": 1})", "scene.json:/layers/0/select/gte: unknown key 'gte'");
    bad(R"({"all": [{"feature": "P.y", "gt": 1}, {"feature": "P.y", "gt": "high"}]})",
        "scene.json:/layers/0/select/all/1/gt: expected a number, got string");
    bad(R"({"all": [{"feature": "P.y"}]})",
        "scene.json:/layers/0/select/all/0: rule on 'P.y' has no comparison");
    bad(R"({"any": {"feature": "P.y", "gt": 1}})",
        "scene.json:/layers/0/select/any: 'any' takes an array");
    bad(R"({"not": [1]})", "scene.json:/layers/0/select/not: a rule must be an object, got array");
    bad(R"({"all": [], "feature": "x"})",
        "scene.json:/layers/0/select/feature: unexpected key 'feature' beside 'all'");
    bad(R"({"feature": 3, "gt": 1})",
        "scene.json:/layers/0/select/feature: expected a feature name, got number");
    bad(R"({"feature": "", "gt": 1})",
        "scene.json:/layers/0/select/feature: the feature name is empty");
    bad(R"({"feature": "x", "in": [1]})", "scene.json:/layers/0/select/in: 'in' takes [low, high]");
    bad(R"({"feature": "x", "in": [1, "b"]})",
        "scene.json:/layers/0/select/in/1: expected a number");
    bad(R"({"feature": "x", "in": [3, 1]})", "scene.json:/layers/0/select/in: 'in' range is empty");
    bad(R"({"speed": 3})", "scene.json:/layers/0/select: a rule needs 'feature'");
    bad(R"({"a/b~": 3, "feature": "x"})", "scene.json:/layers/0/select/a~1b~0: unknown key 'a/b~'");
    bad(R"({"feature": "x", "gt": 1)", "scene.json:/layers/0/select: invalid JSON rule at byte");
    // A number beyond a double is bad input too (found by tests/fuzz/selection_fuzz.cpp).
    bad(R"({"feature": "x", "gt": 1e400})", "scene.json:/layers/0/select: invalid JSON rule");
    test::expect_error([] { parse_rule_json("1e400-03|0&P\"[", "s.json"); },
                       {"s.json:/: invalid JSON rule"});
    test::expect_error([] { parse_rule_json("[1]", "s.json"); },
                       {"s.json:/: a rule must be an object"});
}

TEST(Selection, UnknownFeaturesAreReportedAtTheirKey) {
    const Rule r =
        parse_rule_json(R"({"all": [{"feature": "P.y", "gt": 0.4}, {"feature": "P.w", "ge": 10}]})",
                        "scene.json", "/layers/0/select");
    test::expect_error(
        [&] {
            check_rule_features(r, {"P.x", "P.y", "P.z"});
        },
        {"scene.json:/layers/0/select/all/1/feature: unknown feature 'P.w'"});
    check_rule_features(r, {"P.y", "P.w"});
    test::expect_error([&] { evaluate_rule(r, table()); },
                       {"scene.json:/layers/0/select/all/1/feature: unknown feature 'P.w'"});
    test::expect_error([] { evaluate_rule(parse_rule("speed>1,P.w<2"), table()); },
                       {"--select 'P.w<2': unknown feature 'P.w'"});
}

TEST(Selection, CompactErrors) {
    auto bad = [](const std::string& text, const std::string& expected) {
        test::expect_error([&] { parse_rule(text); }, {expected});
    };
    bad("", "--select: empty selection rule");
    bad("speed>1,", "--select: empty term");
    bad("speed", "--select 'speed': expected FEATURE OP NUMBER");
    bad("speed>", "--select 'speed>': expected a number after the operator");
    bad("speed>fast", "--select 'speed>fast': expected a number");
    bad("speed=>1", "--select 'speed=>1': expected a number");
    bad("<1", "--select '<1': missing feature name");
    bad("speed in 1", "--select 'speed in 1': expected 'FEATURE in LOW..HIGH'");
    bad("speed in 3..1", "--select 'speed in 3..1': range is empty");
    bad("my speed>1", "--select 'my speed>1': malformed feature name");
    bad("{\"feature\": \"x\"}", "--select:/: rule on 'x' has no comparison");
}

}  // namespace
}  // namespace mstamp::core
