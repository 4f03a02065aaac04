// Every bad shader stops the run with "file.lua:LINE: what (layer L, cluster C, frame F)".
#include <gtest/gtest.h>

#include "stamps/stamp_engine.h"
#include "tests/stamps/stamps_test_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

// Five clusters, ids 0..4, alive over frames 1..10.
core::Tracks five_clusters() {
    core::Tracks tracks = test::make_tracks(1, 10);
    for (int c = 0; c < 5; ++c)
        tracks.clusters.push_back(test::make_track(
            c, 1, 10, 0.1f, [=](int f) { return glm::vec3(float(c), float(f), 0); },
            [](int) { return glm::vec3(0, 24, 0); }));
    return tracks;
}

void run_bad(const std::string& text, std::initializer_list<std::string> fragments,
             stamps::SandboxLimits limits = {}) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    const core::Tracks tracks = five_clusters();
    const stamps::ShaderLayer layer{"fish", {"shaders/bad.lua", text}, &tracks, &brushes, limits};
    test::expect_error([&] { stamps::evaluate_stamps({layer}); }, fragments);
}

// Line 1 of every shader; failures come on cluster 3, frame 7 unless said otherwise.
const std::string kHead =
    "function shade(cluster, stamp)\n"
    "  stamp.brush = 'fish'\n"
    "  if cluster.id ~= 3 or cluster.frame ~= 7 then return end\n";

TEST(ShaderErrors, SyntaxError) {
    run_bad("function shade(cluster, stamp)\n  stamp.brush = \nend end\n",
            {"shaders/bad.lua:3:", "near 'end'", "(layer fish)"});
}

TEST(ShaderErrors, RuntimeError) {
    run_bad(kHead + "  local x = nil\n  return x.y\nend\n",
            {"shaders/bad.lua:5: attempt to index a nil value (local 'x') (layer fish, cluster 3, frame 7)"});
}

TEST(ShaderErrors, ErrorWithoutPositionGetsTheLine) {
    run_bad(kHead + "  error({})\nend\n",
            {"shaders/bad.lua:4: error object is a table value (layer fish, cluster 3, frame 7)"});
}

TEST(ShaderErrors, FirstFailingClusterIsReportedWhateverTheThreads) {
    run_bad("function shade(cluster, stamp)\n  stamp.brush = 'fish'\n"
            "  if cluster.id >= 2 and cluster.frame == 4 then error('late') end\nend\n",
            {"shaders/bad.lua:3: late (layer fish, cluster 2, frame 4)"});
}

TEST(ShaderErrors, UnknownBrush) {
    run_bad(kHead + "  stamp.brush = 'whale'\nend\n",
            {"shaders/bad.lua:4: unknown brush 'whale' (the layer has: bird, butterfly, fish, spring)",
             "(layer fish, cluster 3, frame 7)"});
    run_bad("local r = brush_radius('whale')\nfunction shade(c, s) end\n",
            {"shaders/bad.lua:1: brush_radius: unknown brush 'whale'", "(layer fish)"});
}

TEST(ShaderErrors, UnknownClip) {
    run_bad(kHead + "  stamp:play('dance', {loop = true})\nend\n",
            {"shaders/bad.lua:4: unknown clip 'dance' of brush 'fish' (it has: swim)",
             "(layer fish, cluster 3, frame 7)"});
    run_bad("tail = clip_frames('fish', 'dance')\nfunction shade(c, s) end\n",
            {"shaders/bad.lua:1: clip_frames: unknown clip 'dance'", "(layer fish)"});
}

TEST(ShaderErrors, WrongFieldType) {
    run_bad(kHead + "  stamp.scale = 'big'\nend\n",
            {"shaders/bad.lua:4: stamp.scale must be a number or a vec3, got string (layer fish, cluster 3, frame 7)"});
    run_bad(kHead + "  stamp.position = 3\nend\n", {"bad.lua:4: stamp.position must be a vec3, got number"});
    run_bad(kHead + "  stamp.visible = 1\nend\n", {"bad.lua:4: stamp.visible must be a boolean, got number"});
    run_bad(kHead + "  stamp.opacity = 0/0\nend\n", {"bad.lua:4: stamp.opacity is not finite"});
    run_bad(kHead + "  stamp.colour = vec3(1)\nend\n", {"bad.lua:4: stamp has no field 'colour'"});
    run_bad(kHead + "  stamp:play('swim', {loop = 'yes'})\nend\n", {"bad.lua:4: stamp:play: option loop must be a boolean"});
    run_bad(kHead + "  local v = vec3(1, 2, 3) + 'x'\nend\n", {"bad.lua:4: vec3 +: argument 2 must be a vec3, got string"});
    run_bad(kHead + "  local r = cluster.radios\nend\n", {"bad.lua:4: cluster has no field 'radios'"});
}

TEST(ShaderErrors, OutOfRangeValuesAreRefusedWhereStampsFilesWouldRefuseThem) {
    // What stamps.json does not accept (stamps/stamps_io.h), a shader cannot set.
    run_bad(kHead + "  stamp.opacity = 1.5\nend\n",
            {"bad.lua:4: stamp.opacity must be in [0, 1], got 1.5",
             "(layer fish, cluster 3, frame 7)"});
    run_bad(kHead + "  stamp.opacity = -0.25\nend\n",
            {"bad.lua:4: stamp.opacity must be in [0, 1], got -0.25"});
    run_bad(kHead + "  stamp.scale = 0\nend\n", {"bad.lua:4: stamp.scale must be > 0"});
    run_bad(kHead + "  stamp.scale = vec3(1, -1, 1)\nend\n",
            {"bad.lua:4: stamp.scale must be > 0"});
    run_bad(kHead + "  stamp.tint = vec3(1, -0.5, 1)\nend\n",
            {"bad.lua:4: stamp.tint must be >= 0 in every channel"});
}

TEST(ShaderErrors, BrushLeftUnset) {
    run_bad("function shade(cluster, stamp)\n  stamp.opacity = 1\nend\n",
            {"shaders/bad.lua:1: shade() left stamp.brush unset", "(layer fish, cluster 0, frame 1)"});
}

TEST(ShaderErrors, InfiniteLoopHitsTheBudget) {
    run_bad(kHead + "  local n = 0\n  while true do\n    n = n + 1\n  end\nend\n",
            {"shaders/bad.lua:", "instruction budget of 100000 exceeded", "(layer fish, cluster 3, frame 7)"},
            {100000, size_t(64) << 20});
}

TEST(ShaderErrors, PcallCannotSwallowTheBudget) {
    run_bad(kHead + "  while true do pcall(function() while true do end end) end\nend\n",
            {"shaders/bad.lua:4: instruction budget of 100000 exceeded", "(layer fish, cluster 3, frame 7)"},
            {100000, size_t(64) << 20});
}

TEST(ShaderErrors, UnboundedAllocationHitsTheMemoryCap) {
    run_bad(kHead + "  local t = {}\n  for i = 1, 1e9 do\n    t[i] = {i, i, i}\n  end\nend\n",
            {"shaders/bad.lua:", "memory limit of 8 MiB exceeded", "(layer fish, cluster 3, frame 7)"},
            {int64_t(1) << 40, size_t(8) << 20});
    run_bad(kHead + "  local s = 'x'\n  while true do s = s .. s end\nend\n",
            {"shaders/bad.lua:5: memory limit of 8 MiB exceeded", "(layer fish, cluster 3, frame 7)"},
            {int64_t(1) << 40, size_t(8) << 20});
}

TEST(ShaderErrors, NoWayOut) {
    run_bad(kHead + "  os.execute('touch /tmp/mstamp_pwned')\nend\n",
            {"shaders/bad.lua:4: attempt to index a nil value (global 'os') (layer fish, cluster 3, frame 7)"});
    for (const char* call : {"io.open('/etc/passwd')", "require('os')", "load('return 1')", "dofile('/etc/passwd')",
                             "debug.getinfo(1)", "package.loadlib('x', 'y')", "collectgarbage()", "loadstring('x')",
                             "string.dump(shade)", "coroutine.create(shade)", "math.random()"})
        run_bad(kHead + "  " + call + "\nend\n", {"shaders/bad.lua:4: attempt to", "(layer fish, cluster 3, frame 7)"});
    run_bad(kHead + "  math.floor = nil\nend\n", {"shaders/bad.lua:4: the math library is read-only"});
    run_bad(kHead + "  setmetatable({}, {__gc = function() end})\nend\n",
            {"shaders/bad.lua:4: setmetatable: __gc is not allowed in scripts"});
    run_bad(kHead + "  setmetatable({}, {__mode = 'k'})\nend\n", {"shaders/bad.lua:4: setmetatable: __mode is not allowed"});
    run_bad(kHead + "  getmetatable('').__index.upper = nil\nend\n", {"shaders/bad.lua:4: attempt to index a boolean value"});
    // The environment's metatable leads to the library: it is hidden too.
    run_bad(kHead + "  getmetatable(_ENV).__index.clamp = nil\nend\n",
            {"shaders/bad.lua:4: attempt to index a boolean value"});
    run_bad(kHead + "  setmetatable(_ENV, nil)\nend\n", {"shaders/bad.lua:4: cannot change a protected metatable"});
    // rawset cannot write into a library, not even through the state pairs() returns.
    for (const char* lib : {"math", "string", "table", "utf8"})
        run_bad(kHead + "  rawset(" + lib + ", 'n', 1)\nend\n", {"shaders/bad.lua:4: bad argument #1 to 'rawset'"});
    run_bad(kHead + "  local _, t = pairs(math)\n  rawset(t, 'n', 1)\nend\n",
            {"shaders/bad.lua:5: bad argument #1 to 'rawset'"});
}

TEST(ShaderRuntime, LibrariesStayTheSameForEveryCluster) {
    // Reading the libraries still works (fields and pairs), and nothing one cluster does to them
    // is seen by the next: every stamp sees the same count of math functions.
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    const core::Tracks tracks = five_clusters();
    const std::string text =
        "function shade(cluster, stamp)\n  stamp.brush = 'fish'\n"
        "  pcall(rawset, math, 'extra' .. cluster.id, 1)\n"
        "  local n = 0\n  for k, v in pairs(math) do n = n + 1 end\n"
        "  stamp.opacity = n / 100 + math.floor(0.5)\nend\n";
    const stamps::StampSet set =
        stamps::evaluate_stamps({stamps::ShaderLayer{"fish", {"lib.lua", text}, &tracks, &brushes, {}}});
    ASSERT_FALSE(set.stamps.empty());
    const float first = set.stamps.front().opacity;
    EXPECT_GT(first, 0.2f);  // math has more than 20 fields
    for (const stamps::StampInstance& s : set.stamps) EXPECT_EQ(s.opacity, first) << s.cluster;
}

TEST(ShaderErrors, MissingShadeAndBadTail) {
    run_bad("local x = 1\n", {"shaders/bad.lua: the shader defines no function shade(cluster, stamp) (layer fish)"});
    run_bad("tail = 'long'\nfunction shade(c, s) s.brush = 'fish' end\n",
            {"shaders/bad.lua: tail must be a number of frames >= 0", "got string", "(layer fish, cluster 0)"});
    run_bad("head = function(c) return c.nope end\nfunction shade(c, s) s.brush = 'fish' end\n",
            {"shaders/bad.lua:1: cluster has no field 'nope' (layer fish, cluster 0)"});
}

// The shipped brushes' parameter and morph target names, as brush_info gives them.
void run_bad_shape(const std::string& text, std::initializer_list<std::string> fragments) {
    stamps::InMemoryBrushCatalog brushes;
    stamps::BrushInfo fish{"fish", 0.25, {0, 0, 1}, {0, 1, 0}, {{"swim", 1.0}, {"turn", 1.0}}};
    fish.param_names = std::vector<std::string>{"stretch", "taper", "twist", "bend", "bend_axis"};
    fish.morph_targets = {"smile", ""};
    brushes.add(fish);
    const core::Tracks tracks = five_clusters();
    const stamps::ShaderLayer layer{"fish", {"shaders/bad.lua", text}, &tracks, &brushes, {}};
    test::expect_error([&] { stamps::evaluate_stamps({layer}); }, fragments);
}

TEST(ShaderErrors, UnknownParameterIsAnErrorAtTheLineThatSetsIt) {
    run_bad_shape(kHead + "  local b = 0.5\n  stamp.params = {bend = b, wiggle = 1}\nend\n",
                  {"shaders/bad.lua:5: brush 'fish' has no parameter 'wiggle' (it has: stretch, taper, twist, bend, "
                   "bend_axis) (layer fish, cluster 3, frame 7)"});
    run_bad_shape(kHead + "  stamp.params.bend = 0.2\n  stamp.params.coils = 3\nend\n",
                  {"shaders/bad.lua:5: brush 'fish' has no parameter 'coils'", "(layer fish, cluster 3, frame 7)"});
}

TEST(ShaderErrors, NonFiniteParameterIsAnErrorAtTheLineThatSetsIt) {
    run_bad_shape(kHead + "  stamp.params = {bend = 0/0}\nend\n",
                  {"shaders/bad.lua:4: stamp.params.bend must be finite", "(layer fish, cluster 3, frame 7)"});
    run_bad_shape(kHead + "\n  stamp.params.twist = math.huge\nend\n",
                  {"shaders/bad.lua:5: stamp.params.twist must be finite"});
    run_bad_shape(kHead + "  stamp.params = {bend = 'lots'}\nend\n",
                  {"shaders/bad.lua:4: stamp.params.bend must be a number, got string"});
    // Slipped in past the checked write (into a table assigned earlier): at shade()'s line.
    run_bad_shape(kHead + "  local p = {}\n  stamp.params = p\n  p.bend = 0/0\nend\n",
                  {"shaders/bad.lua:1: stamp.params.bend must be a finite number"});
}

TEST(ShaderErrors, MorphAndClipTimeMistakes) {
    run_bad_shape(kHead + "  stamp.morph = {frown = 1}\nend\n",
                  {"shaders/bad.lua:4: brush 'fish' has no morph target 'frown' (it has: smile, (unnamed))"});
    run_bad_shape(kHead + "  stamp.morph = {[2] = 1}\nend\n", {"shaders/bad.lua:4: brush 'fish' has no morph target 2 (it has 2)"});
    run_bad_shape(kHead + "  stamp.morph.smile = 0/0\nend\n", {"shaders/bad.lua:4: stamp.morph.smile must be finite"});
    run_bad_shape(kHead + "  stamp.clip_time = 0.5\nend\n", {"shaders/bad.lua:4: stamp.clip_time: play a clip first"});
    run_bad_shape(kHead + "  stamp:play('swim')\n  stamp.clip_time = 'late'\nend\n",
                  {"shaders/bad.lua:5: stamp.clip_time must be"});
    run_bad_shape(kHead + "  stamp:play('swim', {blend = -1})\nend\n", {"shaders/bad.lua:4: stamp:play: blend must be >= 0"});
}

TEST(ShaderRuntime, LibraryNamesAssignedNilFallBackToTheLibrary) {
    // A global that shadows a library name is the script's own; assigned nil, the name reads
    // the library's value again (as when environments started empty), in every cluster.
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    const core::Tracks tracks = five_clusters();
    const std::string text =
        "local before = clamp(5, 0, 1)\nclamp = function() return 0.25 end\nlocal mine = clamp()\nclamp = nil\n"
        "function shade(cluster, stamp)\n  stamp.brush = 'fish'\n"
        "  stamp.opacity = before * mine * clamp(2, 0, 1) * (rawget(_ENV, 'fps') or fps) / 24\nend\n";
    const stamps::StampSet set =
        stamps::evaluate_stamps({stamps::ShaderLayer{"fish", {"nil.lua", text}, &tracks, &brushes, {}}});
    ASSERT_FALSE(set.stamps.empty());
    for (const stamps::StampInstance& s : set.stamps) EXPECT_EQ(s.opacity, 0.25f) << s.cluster;
}

TEST(ShaderRuntime, GlobalsDoNotLeakBetweenClusters) {
    // Each cluster runs the chunk in a fresh environment: the counter starts over.
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    const core::Tracks tracks = five_clusters();
    const std::string text =
        "count = 0\nlocal calls = 0\n"
        "function shade(cluster, stamp)\n  count = count + 1\n  calls = calls + 1\n"
        "  stamp.brush = 'fish'\n  stamp.position = vec3(count + calls * 100, 0, 0)\nend\n";
    const stamps::StampSet set =
        stamps::evaluate_stamps({stamps::ShaderLayer{"fish", {"g.lua", text}, &tracks, &brushes, {}}});
    for (const stamps::StampFrame& f : set.frames)
        for (const stamps::StampInstance& s : set.stamps_of(f))
            EXPECT_EQ(s.position.x, float(f.frame * 101)) << s.cluster;
}

}  // namespace
}  // namespace mstamp
