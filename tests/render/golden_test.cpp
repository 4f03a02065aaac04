// Golden images (compared by FLIP through the diff code) and bit-exact determinism.
//
// Regenerate the references after an intended change of the renderer's output with
//   MSTAMP_UPDATE_GOLDEN=1 build/tests/render_tests --gtest_filter='Golden.*'
// (see tests/golden/README.md). A failing comparison writes the image, the reference and the
// FLIP heat map to golden_failures/ in the test's working directory.
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "core/atomic_file.h"
#include "render/image_diff.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "tests/render/test_scenes.h"
#include "tests/test_util.h"

namespace mstamp::render {
namespace {

// A re-seeded 32 spp render differs by about 0.027 (noise); a 5% exposure change by 0.08.
constexpr double kFlipThreshold = 0.05;
const std::string kGoldenDir = std::string(MSTAMP_SOURCE_DIR) + "/tests/golden/";

// Writes the two textures of the textured asset: an sRGB PNG colour checker and a linear EXR
// metallic-roughness map (G = roughness stripes, B = metallic halves).
void write_asset_textures(const std::string& base_path, const std::string& mr_path) {
    Image base;
    base.width = base.height = 32;
    base.channels = {"R", "G", "B"};
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const bool odd = ((x / 4) + (y / 4)) % 2;
            const vec3 c = odd ? vec3(0.9f, 0.6f, 0.1f) : vec3(0.1f, 0.3f, 0.8f);
            base.pixels.insert(base.pixels.end(), {c.x, c.y, c.z});
        }
    write_png_srgb(base_path, base);
    Image mr;
    mr.width = mr.height = 32;
    mr.channels = {"R", "G", "B"};
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const float roughness = (y / 8) % 2 ? 0.25f : 0.7f;
            const float metallic = x < 16 ? 1.0f : 0.0f;
            mr.pixels.insert(mr.pixels.end(), {1.0f, roughness, metallic});
        }
    write_exr(mr_path, mr);
}

void compare_with_golden(const std::string& name, const SceneDesc& desc) {
    RenderStats stats;
    const Film film = render(Scene(desc), &stats);
    EXPECT_EQ(stats.nan_samples, 0u);
    const Image image = film_to_image(film, stats, desc.settings.samples, desc.settings.seed, 0);
    const std::string golden = kGoldenDir + name + ".exr";
    if (std::getenv("MSTAMP_UPDATE_GOLDEN")) {
        write_exr(golden, image);
        std::printf("wrote %s\n", golden.c_str());
        return;
    }
    ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " is missing; regenerate (see tests/golden/README.md)";
    const Image reference = read_image(golden);
    ASSERT_EQ(reference.width, image.width);
    ASSERT_EQ(reference.height, image.height);
    // Compare what was written: the half-float beauty of a freshly written EXR.
    test::ScratchDir dir;
    write_exr(dir / "test.exr", image);
    const Image written = read_image(dir / "test.exr");
    const std::vector<std::string> rgb = {"R", "G", "B"};
    const std::vector<float> errors = flip_error_map(select_channels(reference, rgb, golden),
                                                     select_channels(written, rgb, "render"), image.width, image.height);
    double mean = 0;
    for (float e : errors) mean += double(e);
    mean /= double(errors.size());
    if (mean > kFlipThreshold) {
        const std::string out = "golden_failures/";
        core::make_directories(out);
        write_exr(out + name + ".exr", image);
        write_png_srgb(out + name + ".test.png", written);
        write_png_srgb(out + name + ".reference.png", reference);
        write_png_srgb(out + name + ".flip.png", error_heatmap(errors, image.width, image.height));
        ADD_FAILURE() << name << ": mean FLIP " << mean << " > " << kFlipThreshold << "; wrote " << out << name
                      << ".{exr,test.png,reference.png,flip.png}";
    }
}

TEST(Golden, DiffuseBoxWithAreaLight) { compare_with_golden("cornell_box", test::cornell_box(64, 32)); }

TEST(Golden, GlassSphere) { compare_with_golden("glass_sphere", test::glass_sphere_scene(64, 32)); }

TEST(Golden, TexturedMetallicRoughnessAsset) {
    test::ScratchDir dir;
    write_asset_textures(dir / "base.png", dir / "mr.exr");
    compare_with_golden("textured_asset", test::textured_asset_scene(64, 32, dir / "base.png", dir / "mr.exr"));
}

bool same_bytes(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

void expect_identical(const Film& a, const Film& b) {
    EXPECT_TRUE(same_bytes(a.rgba, b.rgba));
    EXPECT_TRUE(same_bytes(a.albedo, b.albedo));
    EXPECT_TRUE(same_bytes(a.normal, b.normal));
    EXPECT_TRUE(same_bytes(a.depth, b.depth));
    EXPECT_TRUE(same_bytes(a.stamp_id, b.stamp_id));
    EXPECT_TRUE(same_bytes(a.cluster_id, b.cluster_id));
}

TEST(Determinism, SameBytesForOneAndTwoThreadsAndAnyTileSize) {
    SceneDesc desc = test::glass_sphere_scene(48, 8);
    Film one, two, tiles;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = render(Scene(desc));
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = render(Scene(desc));
        desc.settings.tile_size = 7;
        tiles = render(Scene(desc));
    }
    expect_identical(one, two);
    expect_identical(one, tiles);
    // And a different seed gives a different image.
    desc.settings.seed = 2;
    const Film other = render(Scene(desc));
    EXPECT_FALSE(same_bytes(one.rgba, other.rgba));
}

TEST(Determinism, WrittenExrPixelsAreIdentical) {
    test::ScratchDir dir;
    const SceneDesc desc = test::cornell_box(32, 4);
    RenderStats s1, s2;
    Film a, b;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        a = render(Scene(desc), &s1);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        b = render(Scene(desc), &s2);
    }
    write_exr(dir / "a.exr", film_to_image(a, s1, 4, 1, 0));
    write_exr(dir / "b.exr", film_to_image(b, s2, 4, 1, 0));
    EXPECT_TRUE(same_bytes(read_image(dir / "a.exr").pixels, read_image(dir / "b.exr").pixels));
}

}  // namespace
}  // namespace mstamp::render
