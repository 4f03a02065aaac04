// Shot assembly: shared prototypes per pose, reuse across frames, eviction, ids, opacity, tint,
// glTF brush materials and determinism over thread counts.
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "core/error.h"
#include "core/io/gltf_asset.h"
#include "render/brush_geometry.h"
#include "render/renderer.h"
#include "render/shot_frame.h"
#include "stamps/gltf_brush.h"
#include "tests/render/test_scenes.h"

namespace mstamp::render {
namespace {

// A procedural card: a square of side `size` in the z = 0 plane facing +z.
class CardBrush final : public stamps::Brush {
public:
    CardBrush() : Brush("card", {stamps::ParamInfo{"size", 1.0, 0.25, 2.0, 0.25}}) {}
    core::Mesh pose_shape(const stamps::PoseKey& key) const override {
        const float h = 0.5f * float(key_param(key, 0));
        core::Mesh m;
        m.positions = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
        m.normals.assign(4, glm::vec3(0, 0, 1));
        m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
        m.triangles = {{0, 1, 2}, {0, 2, 3}};
        return m;
    }
};

MaterialDesc white() { return test::lambert(vec3(0.8f), "card"); }

// Camera on +z looking at the origin, a constant environment; no base geometry.
SceneDesc frame_desc(int width = 48, int height = 24, int samples = 4) {
    SceneDesc s;
    s.environment.type = EnvironmentDesc::Type::Constant;
    s.environment.color = vec3(0.5f);
    s.camera.position = {0, 0, 4};
    s.camera.fov_degrees = 40;
    s.settings.width = width;
    s.settings.height = height;
    s.settings.samples = samples;
    return s;
}

StampPlacement card(float x, float size, int id, int cluster) {
    StampPlacement p;
    p.brush = 0;
    p.params = {double(size)};
    p.transform = glm::translate(glm::mat4(1.0f), {x, 0, 0});
    p.stamp_id = id;
    p.cluster_id = cluster;
    return p;
}

float at(const std::vector<float>& v, int width, int x, int y) { return v[size_t(y) * size_t(width) + size_t(x)]; }

bool same(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

bool same_film(const Film& a, const Film& b) {
    return same(a.rgba, b.rgba) && same(a.albedo, b.albedo) && same(a.normal, b.normal) && same(a.depth, b.depth) &&
           same(a.stamp_id, b.stamp_id) && same(a.cluster_id, b.cluster_id);
}

TEST(ShotFrame, StampsOfOnePoseShareOnePrototypeAndFramesReuseIt) {
    CardBrush brush;
    ShotAssembler shot({&brush}, {}, white());
    const std::vector<StampPlacement> stamps = {card(-0.6f, 1.0f, 1, 10), card(0.6f, 1.0f, 2, 20)};
    ShotFrameStats st;
    auto scene = shot.assemble(frame_desc(), stamps, "frame 1", &st);
    EXPECT_EQ(st.stamps, 2u);
    EXPECT_EQ(st.prototypes.built, 1u);
    EXPECT_EQ(st.prototypes.reused, 0u);
    EXPECT_EQ(st.prototypes.entries, 1u);
    scene = shot.assemble(frame_desc(), stamps, "frame 2", &st);
    EXPECT_EQ(st.prototypes.built, 0u);
    EXPECT_EQ(st.prototypes.reused, 1u);
    EXPECT_EQ(st.prototypes.evicted, 0u);
    // A third pose and a second new one: two built, the old one reused.
    const std::vector<StampPlacement> more = {card(-0.6f, 1.0f, 1, 10), card(0.6f, 0.5f, 2, 20),
                                              card(0.0f, 1.5f, 3, 30)};
    scene = shot.assemble(frame_desc(), more, "frame 3", &st);
    EXPECT_EQ(st.prototypes.built, 2u);
    EXPECT_EQ(st.prototypes.reused, 1u);
    EXPECT_EQ(st.prototypes.entries, 3u);
}

TEST(ShotFrame, UnusedPrototypesAreEvictedUnderTheBudget) {
    CardBrush brush;
    ShotAssembler shot({&brush}, {}, white(), 1);  // one byte: only what the frame uses stays
    ShotFrameStats st;
    auto scene = shot.assemble(frame_desc(), std::vector{card(0, 1.0f, 1, 1), card(1, 0.5f, 2, 2)}, "frame 1", &st);
    EXPECT_EQ(st.prototypes.built, 2u);
    EXPECT_EQ(st.prototypes.evicted, 0u);  // both in use
    EXPECT_EQ(st.prototypes.entries, 2u);
    scene = shot.assemble(frame_desc(), std::vector{card(0, 1.0f, 1, 1)}, "frame 2", &st);
    EXPECT_EQ(st.prototypes.reused, 1u);
    EXPECT_EQ(st.prototypes.evicted, 1u);
    EXPECT_EQ(st.prototypes.entries, 1u);
    // The evicted pose is built again when it comes back.
    scene = shot.assemble(frame_desc(), std::vector{card(1, 0.5f, 2, 2)}, "frame 3", &st);
    EXPECT_EQ(st.prototypes.built, 1u);
    EXPECT_EQ(st.prototypes.evicted, 1u);
}

/// The stamp and cluster ids of the two cards card(-0.7, 0.5, 7, 70) and card(0.7, 0.5, 8, 80)
/// at their centres in a 48 x 24 frame_desc() film.
void expect_two_cards(const Film& film) {
    // 40° vertical field at distance 4: ±1.456 units over 24 rows, ±2.91 over 48 columns.
    const float px = 48.0f / (2 * 2.912f);
    const int left = int(24 - 0.7f * px), right = int(24 + 0.7f * px);
    EXPECT_EQ(at(film.stamp_id, 48, left, 11), 7.0f);
    EXPECT_EQ(at(film.cluster_id, 48, left, 11), 70.0f);
    EXPECT_EQ(at(film.stamp_id, 48, right, 11), 8.0f);
    EXPECT_EQ(at(film.cluster_id, 48, right, 11), 80.0f);
}

TEST(ShotFrame, IdsInTheAovsMatchTheStampsAtTheirPixels) {
    CardBrush brush;
    SetDesc set;
    set.materials = {test::lambert(vec3(0.3f), "ground")};
    set.meshes = {test::quad_mesh({-3, -0.45f, 3}, {6, 0, 0}, {0, 0, -6}, 0)};  // a floor below the cards
    ShotAssembler shot({&brush}, set, white());
    const std::vector<StampPlacement> stamps = {card(-0.7f, 0.5f, 7, 70), card(0.7f, 0.5f, 8, 80)};
    const Film film = render(*shot.assemble(frame_desc(48, 24, 2), stamps, "frame 1"));
    expect_two_cards(film);
    EXPECT_EQ(at(film.stamp_id, 48, 24, 11), -1.0f);    // between the cards: background
    EXPECT_EQ(at(film.stamp_id, 48, 24, 22), -1.0f);    // the set (floor) carries no stamp
    EXPECT_FALSE(std::isinf(at(film.depth, 48, 24, 22)));  // ... but is there
}

TEST(ShotFrame, IdsAreRightWhenTheFrameHasBaseGeometryToo) {
    // Base meshes of the frame come before the instances among Embree's geometry ids; hits on
    // instances must still find their own stamp.
    CardBrush brush;
    SetDesc set;
    set.materials = {test::lambert(vec3(0.3f), "ground")};
    set.meshes = {test::quad_mesh({-3, -0.45f, 3}, {6, 0, 0}, {0, 0, -6}, 0)};
    ShotAssembler shot({&brush}, set, white());
    SceneDesc desc = frame_desc(48, 24, 2);
    desc.materials = {test::lambert(vec3(0.5f), "wall")};
    desc.meshes = {test::quad_mesh({-3, -3, -1}, {6, 0, 0}, {0, 6, 0}, 0),   // behind the cards
                   test::quad_mesh({-3, -3, -2}, {6, 0, 0}, {0, 6, 0}, 0)};  // hidden behind it
    const std::vector<StampPlacement> stamps = {card(-0.7f, 0.5f, 7, 70), card(0.7f, 0.5f, 8, 80)};
    const Film film = render(*shot.assemble(desc, stamps, "frame 1"));
    expect_two_cards(film);
    EXPECT_EQ(at(film.stamp_id, 48, 24, 11), -1.0f);  // the wall between the cards
    EXPECT_NEAR(at(film.depth, 48, 24, 11), 5.0f, 0.05f);
    EXPECT_EQ(at(film.stamp_id, 48, 24, 22), -1.0f);  // the set's floor
    EXPECT_LT(at(film.depth, 48, 24, 22), 5.0f);
}

TEST(ShotFrame, HiddenStampLeavesNoTrace) {
    CardBrush brush;
    ShotAssembler shot({&brush}, {}, white());
    StampPlacement hidden = card(0.0f, 1.0f, 9, 90);
    hidden.transform = glm::translate(glm::mat4(1.0f), {-0.6f, 0, 1});  // in front of the first
    hidden.opacity = 0;
    const std::vector<StampPlacement> with = {card(-0.6f, 1.0f, 1, 10), hidden};
    const std::vector<StampPlacement> without = {card(-0.6f, 1.0f, 1, 10)};
    ShotFrameStats st;
    const Film a = render(*shot.assemble(frame_desc(), with, "frame 1", &st));
    EXPECT_EQ(st.hidden, 1u);
    EXPECT_EQ(st.stamps, 1u);
    const Film b = render(*shot.assemble(frame_desc(), without, "frame 1"));
    EXPECT_TRUE(same_film(a, b));
    for (float id : a.stamp_id) EXPECT_NE(id, 9.0f);
}

TEST(ShotFrame, TintAndOpacityReachTheMaterials) {
    CardBrush brush;
    ShotAssembler shot({&brush}, {}, white());
    StampPlacement tinted = card(-0.7f, 1.0f, 1, 1);
    tinted.tint = {0.5f, 1.0f, 0.25f};
    StampPlacement faded = card(0.7f, 1.0f, 2, 2);
    faded.opacity = 0.5f;
    const int w = 48;
    const Film film = render(*shot.assemble(frame_desc(w, 24, 64), std::vector{tinted, faded}, "frame 1"));
    const float px = 48.0f / (2 * 2.912f);
    const int left = int(24 - 0.7f * px), right = int(24 + 0.7f * px);
    const size_t l = size_t(12) * size_t(w) + size_t(left);
    EXPECT_NEAR(film.albedo[3 * l + 0], 0.8f * 0.5f, 1e-4f);
    EXPECT_NEAR(film.albedo[3 * l + 1], 0.8f, 1e-4f);
    EXPECT_NEAR(film.albedo[3 * l + 2], 0.8f * 0.25f, 1e-4f);
    EXPECT_EQ(film.rgba[4 * l + 3], 1.0f);
    // Half the camera paths pass the faded card (64 samples: binomial σ ≈ 0.06).
    const size_t r = size_t(12) * size_t(w) + size_t(right);
    EXPECT_NEAR(film.rgba[4 * r + 3], 0.5f, 0.2f);
}

TEST(ShotFrame, IdenticalForOneAndTwoThreads) {
    CardBrush brush;
    SetDesc set;
    set.materials = {test::lambert(vec3(0.3f), "ground")};
    set.meshes = {test::quad_mesh({-3, -0.6f, 3}, {6, 0, 0}, {0, 0, -6}, 0)};
    std::vector<StampPlacement> stamps;
    for (int i = 0; i < 12; ++i) {
        StampPlacement p = card(-1.5f + 0.27f * float(i), 0.25f + 0.25f * float(i % 3), i, i / 3);
        p.transform = glm::rotate(p.transform, 0.3f * float(i), glm::vec3(0, 1, 0));
        p.opacity = i % 4 == 0 ? 0.6f : 1.0f;
        stamps.push_back(p);
    }
    SceneDesc desc = frame_desc(40, 24, 8);
    desc.suns = {SunDesc{}};
    Film one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        ShotAssembler shot({&brush}, set, white());
        one = render(*shot.assemble(desc, stamps, "frame 1"));
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        ShotAssembler shot({&brush}, set, white());
        two = render(*shot.assemble(desc, stamps, "frame 1"));
    }
    EXPECT_TRUE(same_film(one, two));
}

TEST(ShotFrame, BadStampsAreErrorsNamingTheStamp) {
    CardBrush brush;
    ShotAssembler shot({&brush}, {}, white());
    auto message = [&](StampPlacement p) -> std::string {
        try {
            shot.assemble(frame_desc(), std::vector{p}, "frame 12");
        } catch (const Error& e) {
            return e.what();
        }
        return "";
    };
    StampPlacement p = card(0, 1, 7, 0);
    p.brush = 5;
    EXPECT_EQ(message(p), "frame 12: stamps/0 (id 7): brush 5 does not exist (1 brushes)");
    p.opacity = 0;  // a hidden stamp must still name a brush that exists
    EXPECT_EQ(message(p), "frame 12: stamps/0 (id 7): brush 5 does not exist (1 brushes)");
    p = card(0, 1, 7, 0);
    p.clip = 0;
    EXPECT_NE(message(p).find("clip 0 does not exist in brush card"), std::string::npos);
    p = card(0, 1, 7, 0);
    p.transform[3][0] = NAN;
    EXPECT_NE(message(p).find("transform is not finite"), std::string::npos);
    p = card(0, 1, 7, 0);
    p.transform = glm::mat4(0.0f);
    EXPECT_NE(message(p).find("transform is singular"), std::string::npos);
    p = card(0, 1, 7, 0);
    p.opacity = 1.5f;
    EXPECT_NE(message(p).find("opacity must be in [0, 1]"), std::string::npos);
    p = card(0, 1, 7, 0);
    p.params = std::vector<double>(7, 1.0);  // size and the five deformers: six
    EXPECT_NE(message(p).find("7 params for brush card, which has 6"), std::string::npos);
    EXPECT_EQ(shot.brush_index("card"), 0);
    EXPECT_EQ(shot.brush_index("fish"), -1);
}

TEST(BrushGeometry, GltfMaterialsMapToRenderMaterials) {
    const stamps::GltfBrush brush(std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/fish.glb");
    const core::GltfAsset& asset = brush.asset();
    TextureCache textures;
    const MaterialDesc fallback = white();
    const std::vector<MaterialDesc> m = brush_materials(brush, textures, fallback);
    ASSERT_EQ(m.size(), asset.materials.size() + 1);
    for (size_t i = 0; i < asset.materials.size(); ++i) {
        const core::GltfMaterial& g = asset.materials[i];
        EXPECT_EQ(m[i].type, MaterialDesc::Type::MetallicRoughness);
        EXPECT_EQ(m[i].base_color, glm::vec3(g.base_color));
        EXPECT_EQ(m[i].metallic, g.metallic);
        EXPECT_EQ(m[i].roughness, g.roughness);
        EXPECT_EQ(m[i].emission, g.emissive);
        EXPECT_EQ(m[i].base_color_texture.empty(), !g.base_color_texture.is_present());
        // Every named texture is in the cache and valid as a material.
        EXPECT_NO_THROW(Material(m[i], textures, "fish"));
    }
    EXPECT_EQ(m.back().name, fallback.name);
    // The posed mesh splits into one prototype mesh per part, each with its material.
    const core::Mesh mesh = brush.pose(brush.key(-1, 0.0));
    const PrototypeDesc proto = brush_prototype(mesh, int(m.size()) - 1, "fish");
    size_t triangles = 0;
    for (const MeshDesc& part : proto.meshes) {
        triangles += part.triangles.size();
        EXPECT_GE(part.material, 0);
        EXPECT_LT(part.material, int(m.size()));
    }
    EXPECT_EQ(triangles, mesh.triangles.size());
}

TEST(BrushGeometry, TexturedGltfBrushMaterialSeesItsTexture) {
    // A 2×1 texture (red, blue), OPAQUE with alpha 0 in the texels: alpha must be ignored.
    auto asset = std::make_shared<core::GltfAsset>();
    asset->path = "memory.glb";
    core::GltfImage img;
    img.width = 2;
    img.height = 1;
    img.rgba = {255, 0, 0, 0, 0, 0, 255, 0};
    asset->images.push_back(img);
    core::GltfMaterial g;
    g.base_color = {1, 1, 1, 1};
    g.base_color_texture.image = 0;
    g.metallic = 0;
    g.roughness = 0.5f;
    asset->materials.push_back(g);
    g.alpha_mode = core::GltfAlphaMode::Mask;
    g.alpha_cutoff = 0.5f;
    asset->materials.push_back(g);
    const stamps::GltfBrush brush(asset, "memory");
    TextureCache textures;
    const std::vector<MaterialDesc> m = brush_materials(brush, textures, white());
    ASSERT_EQ(m.size(), 3u);
    const Material opaque(m[0], textures, "opaque"), masked(m[1], textures, "masked");
    EXPECT_EQ(opaque.opacity({0.25f, 0.5f}), 1.0f);
    EXPECT_FALSE(opaque.has_transparency());
    EXPECT_EQ(masked.opacity({0.25f, 0.5f}), 0.0f);  // alpha 0 under the cutoff
    EXPECT_NEAR(opaque.bsdf({0.25f, 0.5f}).albedo().x, 1.0f, 0.05f);
    EXPECT_NEAR(opaque.bsdf({0.25f, 0.5f}).albedo().z, 0.0f, 0.05f);
}

}  // namespace
}  // namespace mstamp::render
