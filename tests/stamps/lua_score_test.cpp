// Per-point Lua selection scores, and the sandbox they share with the motion shaders.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "stamps/lua_score.h"

#include "core/selection.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

core::FeatureTable table_of(size_t n) {
    core::FeatureTable t;
    t.frame = 12;
    t.time_seconds = 0.5;
    t.point_count = n;
    core::Attribute px{"P.x", {}}, py{"P.y", {}}, speed{"speed", {}}, age{"age", {}};
    for (size_t i = 0; i < n; ++i) {
        px.values.push_back(float(i) * 0.5f);
        py.values.push_back(float(i % 10) * 0.1f);
        speed.values.push_back(float(i % 3));
        age.values.push_back(float(i));
    }
    t.columns = {px, py, speed, age};
    return t;
}

std::vector<float> score(const std::string& text, const core::FeatureTable& t, stamps::SandboxLimits limits = {}) {
    return stamps::LuaScore({"sel/score.lua", text}, limits).evaluate(t);
}

TEST(LuaScore, ReadsFeaturesByNameAndGroup) {
    const core::FeatureTable t = table_of(40);
    const std::vector<float> s = score(
        "function score(p)\n  return p.P.y * 10 + p['P.x'] * 100 + p.speed * 1000 + p.frame * 10000 + p.time\nend\n", t);
    ASSERT_EQ(s.size(), 40u);
    for (size_t i = 0; i < 40; ++i)
        EXPECT_FLOAT_EQ(s[i], float(double(i % 10) + double(i) * 50 + double(i % 3) * 1000 + 120000 + 0.5)) << i;
}

TEST(LuaScore, ThresholdMakesAMask) {
    const core::FeatureTable t = table_of(20);
    const std::vector<float> s = score("function score(p) return smoothstep(0.2, 0.6, p.P.y) end\n", t);
    const std::vector<uint8_t> mask = core::select_by_score(s, 0.5);
    for (size_t i = 0; i < 20; ++i) EXPECT_EQ(mask[i], (i % 10) >= 4 ? 1 : 0) << i;  // 0.5 at P.y = 0.4
    const std::vector<float> b = score("function score(p) return p.age > 5 end\n", t);
    EXPECT_EQ(b[5], 0.0f);
    EXPECT_EQ(b[6], 1.0f);
}

TEST(LuaScore, IdenticalForOneAndTwoThreads) {
    const core::FeatureTable t = table_of(20000);
    const std::string text = "function score(p) return noise(p.P.x, p.P.y, 0.5) + rand(p.age, 3) end\n";
    std::vector<float> a, b;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        a = score(text, t);
    }
    {
        tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
        b = score(text, t);
    }
    EXPECT_EQ(a, b);
}

TEST(LuaScore, GlobalsAreReadOnlyWhileScoring) {
    const core::FeatureTable t = table_of(10);
    test::expect_error([&] { score("n = 0\nfunction score(p)\n  n = n + 1\n  return n\nend\n", t); },
                       {"sel/score.lua:3: a score script cannot assign here", "(frame 12, point 0)"});
}

TEST(LuaScore, BadScripts) {
    const core::FeatureTable t = table_of(100);
    test::expect_error([&] { score("function score(p)\n  return p.sped\nend\n", t); },
                       {"sel/score.lua:2: unknown feature 'sped' (the frame has: P.x, P.y, speed, age)",
                        "(frame 12, point 0)"});
    test::expect_error([&] { score("function score(p)\n  return p.P.w\nend\n", t); },
                       {"sel/score.lua:2: unknown feature 'P.w'"});
    test::expect_error([&] { score("function score(p)\n  if p.age == 57 then return 'x' end\n  return 1\nend\n", t); },
                       {"sel/score.lua:1: score() must return a number, got string (frame 12, point 57)"});
    test::expect_error([&] { score("function score(p) return ( end\n", t); }, {"sel/score.lua:1:", "near 'end'"});
    test::expect_error([&] { score("local x = 1\n", t); }, {"sel/score.lua: the script defines no function score(p)"});
    test::expect_error([&] { score("function score(p)\n  while true do end\nend\n", t, {1000, size_t(16) << 20}); },
                       {"sel/score.lua:2: instruction budget of 1000 exceeded", "(frame 12, point 0)"});
    test::expect_error([&] { score("function score(p)\n  return os.time()\nend\n", t); },
                       {"sel/score.lua:2: attempt to index a nil value (global 'os')"});
    test::expect_error(
        [&] { score("function score(p)\n  local s = string.rep('x', 1 << 30)\n  return #s\nend\n", t, {1000000, size_t(4) << 20}); },
        {"sel/score.lua:2: memory limit of 4 MiB exceeded", "(frame 12, point 0)"});
}

TEST(LuaSandbox, SafeLibrariesAreThereAndUnsafeOnesAreNot) {
    const core::FeatureTable t = table_of(1);
    const std::string text =
        "local ok = type(pairs) == 'function' and type(ipairs) == 'function' and type(select) == 'function'\n"
        "  and type(pcall) == 'function' and type(setmetatable) == 'function' and type(tostring) == 'function'\n"
        "  and math.sqrt(16) == 4 and string.format('%d', 3) == '3' and table.concat({1, 2}, ',') == '1,2'\n"
        "  and utf8.char(65) == 'A' and ('abc'):upper() == 'ABC'\n"
        "local gone = io == nil and os == nil and require == nil and load == nil and loadstring == nil\n"
        "  and dofile == nil and loadfile == nil and debug == nil and package == nil and collectgarbage == nil\n"
        "  and string.dump == nil and math.random == nil and coroutine == nil and print == nil\n"
        "local n = 0\nfor k in pairs(math) do n = n + 1 end\n"
        "function score(p) return (ok and 1 or 0) + (gone and 2 or 0) + (n > 20 and 4 or 0) end\n";
    EXPECT_EQ(score(text, t)[0], 7.0f);
}

}  // namespace
}  // namespace mstamp
