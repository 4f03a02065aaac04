// Golden images and bit-exact determinism. Each golden is compared channel by channel
// (tests/golden_compare.h): beauty by RMSE on the unclamped linear values and by FLIP, ids
// exactly, albedo / N / Z within a tight tolerance, under thresholds measured from the
// seed-to-seed noise of each scene (tests/golden/README.md; `Golden.DISABLED_SeedToSeedNoise`
// prints the measurement).
//
// Regenerate the references after an intended change of the renderer's output with
//   MSTAMP_UPDATE_GOLDEN=1 build/tests/render_tests --gtest_filter='Golden.*'
// which still runs the independent checks, prints the old-vs-new figures and reports the tests
// as skipped, never passed. A failing comparison writes the image, the reference and the FLIP
// heat map to golden_failures/ in the test's working directory.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>

#include "core/atomic_file.h"
#include "render/image_diff.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "tests/golden_compare.h"
#include "tests/render/test_scenes.h"
#include "tests/test_util.h"

namespace mstamp::render {
namespace {

const std::string kGoldenDir = std::string(MSTAMP_SOURCE_DIR) + "/tests/golden/";

// Measured with Golden.DISABLED_SeedToSeedNoise (tests/golden/README.md): re-seeding the 32 spp
// renders gives a beauty relative RMSE of at least 0.020 (cornell_box; 0.056 textured_asset, 0.81
// glass_sphere) and a mean FLIP of at least 0.027 (textured_asset). The thresholds are a tenth of
// the smallest, rounded down: far above the zero a deterministic renderer gives for the same seed,
// below what a 1% exposure change gives (relative RMSE 0.0087, FLIP 0.025 or more).
test::GoldenTolerances tolerances() {
    test::GoldenTolerances t;
    t.beauty_relative_rmse = 0.002;
    t.beauty_flip = 0.0025;
    return t;
}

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

/// The render of `desc` as written to an EXR and read back (half-float beauty, float AOVs),
/// after the checks that need no golden: no NaN sample, a finite and not all-black beauty.
/// `*image`, when given, receives the image as rendered (what a golden is written from).
Image render_checked(const SceneDesc& desc, const std::string& name, Image* rendered = nullptr) {
    RenderStats stats;
    const Film film = render(Scene(desc), &stats);
    EXPECT_EQ(stats.nan_samples, 0u) << name;
    Image image = film_to_image(film, stats, desc.settings.samples, desc.settings.seed, 0);
    // The render time would make every rewrite of an unchanged golden differ.
    std::erase_if(image.metadata, [](const auto& kv) { return kv.first == "mstamp:seconds"; });
    if (rendered) *rendered = image;
    test::ScratchDir dir;
    write_exr(dir / "test.exr", image);
    Image written = read_image(dir / "test.exr");
    double sum = 0;
    bool finite = true;
    for (const float v : select_channels(written, {"R", "G", "B"}, name)) {
        finite = finite && std::isfinite(v);
        sum += double(v);
    }
    EXPECT_TRUE(finite) << name << ": the beauty has non-finite values";
    EXPECT_GT(sum, 0.0) << name << ": the beauty is black";
    return written;
}

void compare_with_golden(const std::string& name, const SceneDesc& desc) {
    Image rendered;
    const Image written = render_checked(desc, name, &rendered);
    const std::string golden = kGoldenDir + name + ".exr";
    std::optional<test::GoldenReport> report;
    if (std::filesystem::exists(golden))
        report = test::compare_golden_images(read_image(golden), written, tolerances());
    if (test::is_golden_update_mode()) {
        if (::testing::Test::HasFailure())
            FAIL() << name << ": the checks above failed; the golden is not rewritten";
        std::printf("%s: old vs new: %s\n", name.c_str(),
                    report ? report->figures.c_str() : "(no old golden)");
        write_exr(golden, rendered);
        GTEST_SKIP() << "rewrote " << golden
                     << " (update mode: not a pass; commit it on its own with the figures)";
    }
    ASSERT_TRUE(report) << golden << " is missing; regenerate (see tests/golden/README.md)";
    if (!report->passed()) {
        const std::string out = "golden_failures/";
        core::make_directories(out);
        const Image reference = read_image(golden);
        const std::vector<std::string> rgb = {"R", "G", "B"};
        write_exr(out + name + ".exr", written);
        write_png_srgb(out + name + ".test.png", written);
        write_png_srgb(out + name + ".reference.png", reference);
        write_png_srgb(out + name + ".flip.png",
                       error_heatmap(flip_error_map(select_channels(reference, rgb, golden),
                                                    select_channels(written, rgb, "render"),
                                                    written.width, written.height),
                                     written.width, written.height));
        std::string why;
        for (const std::string& f : report->failures) why += "\n  " + f;
        ADD_FAILURE() << name << " differs from its golden:" << why << "\n  (" << report->figures
                      << ")\n  wrote " << out << name << ".{exr,test.png,reference.png,flip.png}";
    }
}

TEST(Golden, DiffuseBoxWithAreaLight) { compare_with_golden("cornell_box", test::cornell_box(64, 32)); }

TEST(Golden, GlassSphere) { compare_with_golden("glass_sphere", test::glass_sphere_scene(64, 32)); }

TEST(Golden, TexturedMetallicRoughnessAsset) {
    test::ScratchDir dir;
    write_asset_textures(dir / "base.png", dir / "mr.exr");
    compare_with_golden("textured_asset", test::textured_asset_scene(64, 32, dir / "base.png", dir / "mr.exr"));
}

// Prints the figures tests/golden/README.md quotes and the thresholds above derive from: for
// each golden scene, what re-seeding (seeds 2-5 against seed 1) and a 1% / 3% exposure change do
// to the beauty's relative RMSE and mean FLIP and to every other channel. Run with
//   build/tests/render_tests --gtest_filter='Golden.DISABLED_SeedToSeedNoise'
//   --gtest_also_run_disabled_tests
TEST(Golden, DISABLED_SeedToSeedNoise) {
    test::ScratchDir dir;
    write_asset_textures(dir / "base.png", dir / "mr.exr");
    const std::vector<std::pair<std::string, std::function<SceneDesc()>>> scenes = {
        {"cornell_box", [] { return test::cornell_box(64, 32); }},
        {"glass_sphere", [] { return test::glass_sphere_scene(64, 32); }},
        {"textured_asset",
         [&] { return test::textured_asset_scene(64, 32, dir / "base.png", dir / "mr.exr"); }},
    };
    test::GoldenTolerances report_only;
    report_only.beauty_relative_rmse = report_only.beauty_flip = 1e30;
    for (const auto& [name, make] : scenes) {
        SceneDesc desc = make();
        const Image base = render_checked(desc, name);
        for (uint32_t seed = 2; seed <= 5; ++seed) {
            desc.settings.seed = seed;
            const test::GoldenReport r =
                test::compare_golden_images(base, render_checked(desc, name), report_only);
            std::printf("%s seed 1 vs %u: %s\n", name.c_str(), unsigned(seed), r.figures.c_str());
        }
        for (const float exposure : {1.01f, 1.03f}) {
            Image brighter = base;
            const size_t n = brighter.channels.size();
            for (const char* c : {"R", "G", "B"})
                for (size_t p = 0; p < size_t(brighter.width) * size_t(brighter.height); ++p)
                    brighter.pixels[p * n + size_t(brighter.channel(c))] *= exposure;
            const test::GoldenReport r = test::compare_golden_images(base, brighter, report_only);
            std::printf("%s exposure x%.2f: relative RMSE %.3g, FLIP %.3g\n", name.c_str(),
                        double(exposure), r.relative_rmse, r.flip);
        }
    }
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
