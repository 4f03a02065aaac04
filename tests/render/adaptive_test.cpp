// Adaptive sampling (RenderSettings::noise_target): each pixel is the fixed render at its own
// sample count, samples go where the error is, any thread count gives the same bytes.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "core/error.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "tests/render/test_scenes.h"

namespace mstamp::render {
namespace {

SceneDesc adaptive_box(float target, int min_samples = 4, int samples = 64) {
    SceneDesc desc = test::cornell_box(32, samples);
    desc.settings.noise_target = target;
    desc.settings.min_samples = min_samples;
    return desc;
}

bool same_pixel(const Film& a, const Film& b, size_t p) {
    return std::memcmp(&a.rgba[4 * p], &b.rgba[4 * p], 4 * sizeof(float)) == 0 &&
           std::memcmp(&a.albedo[3 * p], &b.albedo[3 * p], 3 * sizeof(float)) == 0 &&
           std::memcmp(&a.normal[3 * p], &b.normal[3 * p], 3 * sizeof(float)) == 0 && a.depth[p] == b.depth[p];
}

TEST(Adaptive, EveryPixelIsTheFixedRenderAtItsOwnCount) {
    RenderStats stats;
    const Film adaptive = render(Scene(adaptive_box(0.2f)), &stats);
    std::map<int, size_t> counts;  // spp → pixels
    for (float n : adaptive.spp) ++counts[int(n)];
    // Counts double from the first pass: 4, 8, 16, 32, 64 only.
    for (const auto& [n, pixels] : counts) {
        EXPECT_TRUE(n == 4 || n == 8 || n == 16 || n == 32 || n == 64) << n;
        EXPECT_GT(pixels, 0u);
        SceneDesc fixed = test::cornell_box(32, n);
        const Film f = render(Scene(fixed));
        size_t same = 0;
        for (size_t p = 0; p < adaptive.spp.size(); ++p)
            if (int(adaptive.spp[p]) == n && same_pixel(adaptive, f, p)) ++same;
        EXPECT_EQ(same, pixels) << "pixels at " << n << " spp";
    }
    EXPECT_EQ(counts.size(), 5u) << "every pass count occurs at this target";
    // The samples taken are what the film says.
    double total = 0;
    for (float n : adaptive.spp) total += double(n);
    EXPECT_EQ(double(stats.paths), total);
    EXPECT_GE(stats.passes, 2);
}

/// RMS over pixels and RGB of (film − reference) / max(reference, 0.05): the error adaptive
/// sampling aims at.
double relative_rmse(const Film& film, const Film& ref) {
    double e = 0;
    for (size_t i = 0; i < film.spp.size(); ++i)
        for (size_t c = 0; c < 3; ++c) {
            const double r = ref.rgba[4 * i + c], d = (double(film.rgba[4 * i + c]) - r) / std::max(r, 0.05);
            e += d * d;
        }
    return std::sqrt(e / double(3 * film.spp.size()));
}

double mean_spp(const Film& film) {
    double mean = 0;
    for (float n : film.spp) mean += double(n) / double(film.spp.size());
    return mean;
}

TEST(Adaptive, SamplesGoWhereTheErrorIs) {
    const Film film = render(Scene(adaptive_box(0.1f)));
    const auto [lo, hi] = std::minmax_element(film.spp.begin(), film.spp.end());
    EXPECT_LE(*lo, 8.0f);
    EXPECT_EQ(*hi, 64.0f);
    const double mean = mean_spp(film);
    EXPECT_LT(mean, 0.8 * 64);
    // At fewer samples in all than a fixed render, a smaller error against a converged
    // reference (another seed): the samples went where they were needed.
    SceneDesc converged = test::cornell_box(32, 2048);
    converged.settings.seed = 9;
    const Film ref = render(Scene(converged));
    const int equal = int(std::ceil(mean));
    const Film fixed = render(Scene(test::cornell_box(32, equal)));
    EXPECT_LT(relative_rmse(film, ref), relative_rmse(fixed, ref)) << "adaptive at " << mean << " spp, fixed at " << equal;
    // A looser target takes fewer samples.
    EXPECT_LT(mean_spp(render(Scene(adaptive_box(0.2f)))), mean);
}

TEST(Adaptive, NoTargetIsTheFixedRenderAndAnUnreachableOneTakesEverySample) {
    const Film fixed = render(Scene(test::cornell_box(32, 16)));
    for (float n : fixed.spp) ASSERT_EQ(n, 16.0f);
    const Film all = render(Scene(adaptive_box(1e-9f, 4, 16)));
    for (size_t p = 0; p < fixed.spp.size(); ++p) {
        ASSERT_EQ(all.spp[p], 16.0f);
        ASSERT_TRUE(same_pixel(all, fixed, p)) << p;
    }
}

TEST(Adaptive, SameBytesForOneAndTwoThreads) {
    Film one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = render(Scene(adaptive_box(0.2f)));
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        SceneDesc desc = adaptive_box(0.2f);
        desc.settings.tile_size = 7;
        two = render(Scene(desc));
    }
    ASSERT_EQ(one.spp, two.spp);
    for (size_t p = 0; p < one.spp.size(); ++p) ASSERT_TRUE(same_pixel(one, two, p)) << p;
}

TEST(Adaptive, BadSettingsAreErrors) {
    SceneDesc desc = adaptive_box(-0.1f);
    EXPECT_THROW(Scene{desc}, Error);
    desc = adaptive_box(std::numeric_limits<float>::infinity());
    EXPECT_THROW(Scene{desc}, Error);
    desc = adaptive_box(0.1f, -1);
    EXPECT_THROW(Scene{desc}, Error);
    // A first pass above the most a pixel takes is the most.
    EXPECT_EQ(first_pass_samples(adaptive_box(0.1f, 100, 16).settings), 16);
    EXPECT_EQ(first_pass_samples(adaptive_box(0.1f, 0, 256).settings), 16);   // samples / 16
    EXPECT_EQ(first_pass_samples(adaptive_box(0.1f, 0, 64).settings), 8);     // at least 8
    EXPECT_EQ(first_pass_samples(adaptive_box(0.0f, 4, 64).settings), 64);    // off: all
}

}  // namespace
}  // namespace mstamp::render
