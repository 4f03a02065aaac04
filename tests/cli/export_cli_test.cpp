// mstamp export: the glTF scene plays back in Blender 3.4 (its own importer, `blender -b`) with
// the world-space vertices of the baked PLY sequence; the PLY sequence is the renderer's
// geometry (a stamp's pose from `mstamp pose`, placed by its stamps.json record); bad requests
// exit 2 naming the place and write nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/atomic_file.h"
#include "core/frame.h"
#include "core/io/gltf_asset.h"
#include "core/io/ply_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

namespace fs = std::filesystem;

const std::string kScenes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/";

std::string blender() { return fs::exists("/usr/bin/blender") ? "/usr/bin/blender" : ""; }

// Four layers over the demo wave, one brush kind each: node TRS clips (butterfly), a skin
// (fish), a procedural brush (spring) and morph targets (blob, made here). Brush index = layer
// index.
const char* const kLayers[] = {"butterflies", "fish", "springs", "blobs"};

/// A brush whose only animation is a morph weight: a square that bulges into a tent and back.
void write_blob_brush(const std::string& path) {
    core::GltfAsset a;
    core::GltfPrimitive p;
    p.positions = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}, {0, 0, 0}};
    p.triangles = {{0, 4, 1}, {1, 4, 2}, {2, 4, 3}, {3, 4, 0}};
    core::GltfMorphTarget bulge;
    bulge.positions = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 1.5f, 0}};
    p.targets.push_back(bulge);
    core::GltfMesh mesh;
    mesh.name = "blob";
    mesh.primitives.push_back(p);
    mesh.weights = {0.0f};
    mesh.target_names = {"bulge"};
    a.meshes.push_back(mesh);
    core::GltfNode node;
    node.name = "blob";
    node.mesh = 0;
    a.nodes.push_back(node);
    core::GltfAnimation pulse;
    pulse.name = "pulse";
    core::GltfSampler s;
    s.times = {0.0f, 0.25f, 0.5f};
    s.values = {0.0f, 1.0f, 0.0f};
    s.components = 1;
    pulse.samplers.push_back(s);
    pulse.channels.push_back({0, 0, core::GltfPath::Weights});
    pulse.duration = 0.5f;
    a.animations.push_back(pulse);
    a.roots = {0};
    core::finalize_hierarchy(a);
    core::write_glb(path, a);
}
constexpr int kFirst = 3, kLast = 8;

/// The scene in `dir`, with the shipped demo input, brushes and shaders linked beside it.
std::string write_scene(const test::ScratchDir& dir) {
    for (const char* folder : {"demo", "brushes", "shaders"})
        fs::create_directory_symlink(kScenes + folder, dir / folder);
    write_blob_brush(dir / "blob.glb");
    // Pulsing, turning, fading in and tinted: what glTF carries is checked, the rest warned about.
    test::write_text(dir / "blob.lua", R"(
function shade(cluster, stamp)
  stamp.brush = "blob"
  stamp.position = cluster.center
  stamp.scale = 0.05
  stamp:orient(vec3(math.cos(cluster.frame), 0, math.sin(cluster.frame)), vec3(0, 1, 0))
  stamp:play("pulse", {loop = true, start = cluster.birth})
  stamp.opacity = math.min(1, 0.25 * cluster.age + 0.25)
  stamp.tint = vec3(1, 0.5, 0.5)
end
)");
    const std::string scene = dir / "shot.json";
    test::write_text(scene, R"({
  "format": "mstamp.scene/1",
  "frames": {"start": 1, "end": 12, "fps": 24},
  "input": {"type": "mesh", "path": "demo/wave.####.ply"},
  "layers": [
    {"name": "butterflies", "select": {"feature": "P.y", "gt": 0.06},
     "cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3.0, "velocity": "cluster"},
     "brushes": {"butterfly": {"path": "brushes/butterfly.glb"}},
     "shader": {"path": "shaders/butterfly.lua"}},
    {"name": "fish", "select": {"feature": "P.y", "gt": 0.03},
     "cluster": {"radius": 0.3, "tolerance": 0.3, "max_velocity": 3.0, "velocity": "cluster"},
     "brushes": {"fish": {"path": "brushes/fish.glb"}},
     "shader": {"path": "shaders/fish.lua"}},
    {"name": "springs", "select": {"feature": "P.y", "gt": 0.0},
     "cluster": {"radius": 0.35, "tolerance": 0.3, "max_velocity": 3.0, "velocity": "points"},
     "brushes": {"spring": {"procedural": "spring"}},
     "shader": {"path": "shaders/spring.lua"}},
    {"name": "blobs", "select": {"feature": "P.y", "gt": 0.06},
     "cluster": {"radius": 0.3, "tolerance": 0.3, "max_velocity": 3.0, "velocity": "cluster"},
     "brushes": {"blob": {"path": "blob.glb"}},
     "shader": {"path": "blob.lua"}}
  ]
})");
    return scene;
}

/// Points of one stamp on one frame.
using Points = std::vector<glm::vec3>;
/// frame → "layer/stamp_id" → points.
using FramePoints = std::map<int, std::map<std::string, Points>>;

FramePoints read_ply_sequence(const std::string& pattern_dir, int first, int last) {
    FramePoints out;
    for (int f = first; f <= last; ++f) {
        char name[64];
        std::snprintf(name, sizeof name, "shot.%04d.ply", f);
        const core::Frame frame = core::read_ply((fs::path(pattern_dir) / name).string());
        const core::Attribute* id = frame.attribute("stamp_id");
        const core::Attribute* brush = frame.attribute("brush");
        EXPECT_TRUE(id && brush && frame.attribute("cluster"))
            << name << " lacks the id properties";
        if (!id || !brush) continue;
        auto& stamps = out[f];
        for (size_t i = 0; i < frame.size(); ++i) {
            const std::string key = std::string(kLayers[int(brush->values[i])]) + "/" +
                                    std::to_string(int(id->values[i]));
            stamps[key].push_back(frame.positions[i]);
        }
    }
    return out;
}

float extent(const Points& p) {
    const core::Bounds b = core::bounds_of(p);
    return b.is_empty ? 0.0f : glm::length(b.max - b.min);
}

/// How many points of `from` have no point of `to` within `tolerance` (a hash grid of cells
/// `tolerance` wide: the partner is in the point's cell or a neighbouring one). Both directions
/// zero is a Hausdorff distance within `tolerance`, whatever order the points come in.
size_t unmatched(const Points& from, const Points& to, float tolerance) {
    auto cell = [&](const glm::vec3& p) { return glm::ivec3(glm::floor(p / tolerance)); };
    auto hash = [](const glm::ivec3& c) {
        return (int64_t(c.x) * 73856093) ^ (int64_t(c.y) * 19349663) ^ (int64_t(c.z) * 83492791);
    };
    std::unordered_map<int64_t, std::vector<size_t>> grid;
    for (size_t i = 0; i < to.size(); ++i) grid[hash(cell(to[i]))].push_back(i);
    size_t missing = 0;
    for (const glm::vec3& p : from) {
        const glm::ivec3 c = cell(p);
        bool found = false;
        for (int dx = -1; dx <= 1 && !found; ++dx)
            for (int dy = -1; dy <= 1 && !found; ++dy)
                for (int dz = -1; dz <= 1 && !found; ++dz) {
                    auto it = grid.find(hash(c + glm::ivec3(dx, dy, dz)));
                    if (it == grid.end()) continue;
                    for (size_t j : it->second)
                        if (glm::length(p - to[j]) <= tolerance) {
                            found = true;
                            break;
                        }
                }
        if (!found) ++missing;
    }
    return missing;
}

TEST(Export, GlbPlaysBackInBlenderWithThePlyGeometry) {
    if (blender().empty()) GTEST_SKIP() << "blender is not installed (tools/setup.sh installs it)";
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    const std::string range = " --frames " + std::to_string(kFirst) + "-" + std::to_string(kLast);
    test::CliResult r =
        test::mstamp_cli("export " + scene + " --out " + (dir / "shot.glb") + range);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("warning: " + (dir / "shot.glb") +
                            ": glTF has no per-instance opacity or tint: "),
              std::string::npos)
        << r.output;
    // The .gltf form holds the same scene.
    r = test::mstamp_cli("export " + scene + " --out " + (dir / "shot.gltf") + range);
    ASSERT_EQ(r.code, 0) << r.output;
    const core::GltfAsset glb = core::load_gltf(dir / "shot.glb"),
                          gltf = core::load_gltf(dir / "shot.gltf");
    EXPECT_EQ(gltf.nodes.size(), glb.nodes.size());
    ASSERT_EQ(gltf.animations.size(), 1u);
    EXPECT_EQ(gltf.animations[0].channels.size(), glb.animations[0].channels.size());
    r = test::mstamp_cli("export " + scene + " --out " + (dir / "ply/shot.####.ply") + range);
    ASSERT_EQ(r.code, 0) << r.output;
    const FramePoints reference = read_ply_sequence(dir / "ply", kFirst, kLast);

    // The test is only worth something if every brush kind is on screen somewhere.
    std::map<std::string, size_t> per_layer;
    Points all;
    for (const auto& [frame, stamps] : reference)
        for (const auto& [key, points] : stamps) {
            per_layer[key.substr(0, key.find('/'))] += points.size();
            all.insert(all.end(), points.begin(), points.end());
        }
    for (const char* layer : kLayers) EXPECT_GT(per_layer[layer], 0u) << "no " << layer << " drawn";
    const float size = extent(all);
    ASSERT_GT(size, 0.0f);
    const float tolerance = 1e-4f * size;

    const std::string positions = dir / "blender.jsonl";
    r = test::shell("timeout 300 " + blender() + " -b --factory-startup --python " + MSTAMP_SOURCE_DIR +
              "/tests/cli/blender_positions.py -- " + (dir / "shot.glb") + " " + positions +
              " 24 " + std::to_string(kLast - kFirst + 1));
    ASSERT_EQ(r.code, 0) << r.output;
    FramePoints played;
    std::istringstream lines(core::read_file(positions));
    std::string line;
    while (std::getline(lines, line)) {
        const nlohmann::json j = nlohmann::json::parse(line);
        Points p;
        const std::vector<float> xyz = j["points"].get<std::vector<float>>();
        for (size_t i = 0; i + 2 < xyz.size(); i += 3)
            p.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
        // A hidden object (scale 0) collapses onto one point; it draws nothing.
        if (extent(p) <= 1e-6f * size) continue;
        Points& dst = played[kFirst + j["frame"].get<int>()][j["stamp"].get<std::string>()];
        dst.insert(dst.end(), p.begin(), p.end());
    }

    size_t compared = 0;
    for (int f = kFirst; f <= kLast; ++f) {
        const auto& want = reference.count(f) ? reference.at(f) : std::map<std::string, Points>{};
        const auto& got = played.count(f) ? played.at(f) : std::map<std::string, Points>{};
        for (const auto& [key, points] : want) {
            auto it = got.find(key);
            if (it == got.end()) {
                ADD_FAILURE() << "frame " << f << ": stamp " << key << " is not visible in Blender";
                continue;
            }
            EXPECT_EQ(it->second.size(), points.size()) << "frame " << f << " stamp " << key;
            EXPECT_EQ(unmatched(it->second, points, tolerance), 0u)
                << "frame " << f << " stamp " << key << ": Blender vertices farther than "
                << tolerance << " from mstamp's";
            EXPECT_EQ(unmatched(points, it->second, tolerance), 0u)
                << "frame " << f << " stamp " << key << ": mstamp vertices farther than "
                << tolerance << " from Blender's";
            ++compared;
        }
        for (const auto& [key, points] : got)
            EXPECT_TRUE(want.count(key))
                << "frame " << f << ": stamp " << key << " is visible in Blender only";
    }
    EXPECT_GT(compared, 6u);
}

/// Every regular file under `dir` (links into the shipped scenes are not followed).
std::vector<std::string> files_under(const test::ScratchDir& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir.path()))
        if (e.is_regular_file() && !e.is_symlink())
            out.push_back(fs::relative(e.path(), dir.path()).string());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(Export, BadRequestsExitTwoNamingThePlaceAndWriteNothing) {
    test::ScratchDir dir;
    const std::string scene = write_scene(dir);
    test::write_text(dir / "afile", "not a folder\n");
    fs::create_directories(dir / "seq/shot.0005.ply");  // a folder where frame 5 goes
    const std::vector<std::string> before = files_under(dir);
    struct Case {
        std::string args, message;
    };
    const std::vector<Case> cases = {
        {"--out " + (dir / "shot.fbx"),
         "unknown format '.fbx'; expected .glb, .gltf, NAME.####.ply or NAME.####.obj"},
        {"--out " + (dir / "shot.####.glb"), "a glTF export is one file"},
        {"--out " + (dir / "shot.ply"),
         "one file per frame; name it with a frame field (shot.####.ply)"},
        {"--out " + (dir / "shot.glb") + " --layer birds",
         "--layer birds: " + scene +
             " has no such layer (layers: butterflies, fish, springs, blobs)"},
        {"--out " + (dir / "shot.glb") + " --frames 5-40",
         "--frames 5-40 is outside the scene's frames 1-12"},
        {"--out " + (dir / "afile/shot.glb"),
         "--out " + (dir / "afile/shot.glb") + ": the folder cannot be written"},
        {"--out " + (dir / "seq/shot.####.ply") + " --frames 3-8", dir / "seq/shot.0005.ply"},
    };
    for (const Case& c : cases) {
        const test::CliResult r = test::mstamp_cli("export " + scene + " " + c.args);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    }
    // Frames 3 and 4 of the sequence were written before frame 5 failed: they are gone again.
    EXPECT_EQ(files_under(dir), before);
}

}  // namespace
}  // namespace mstamp
