// The sampler: deterministic per (seed, pixel, sample, dimension), stratified, uniform.
#include <set>

#include <gtest/gtest.h>

#include "render/camera.h"
#include "render/image_diff.h"
#include "render/sampler.h"

namespace mstamp::render {
namespace {

TEST(Sampler, DependsOnlyOnSeedPixelSampleAndDimension) {
    Sampler a(1), b(1), c(2);
    a.start(3, 4, 17);
    const float a0 = a.get_1d();
    const vec2 a1 = a.get_2d();
    // Other pixels visited in between do not matter.
    b.start(9, 9, 5);
    b.get_2d();
    b.start(3, 4, 17);
    EXPECT_EQ(b.get_1d(), a0);
    EXPECT_EQ(b.get_2d(), a1);
    b.start(3, 4, 17);
    b.set_dimension(1);
    EXPECT_EQ(b.get_2d(), a1);
    c.start(3, 4, 17);
    EXPECT_NE(c.get_1d(), a0);
}

// Burley's construction written out as its paper does: shuffle the index by an Owen scramble
// keyed per (pixel, dimension), take Sobol dimensions 0 and 1 of the shuffled index and Owen
// scramble each with its own key. The sampler reaches the same values with fewer bit
// reversals (it keeps the index reversed and reads dimension 1 through reversed tables).
TEST(Sampler, EqualsBurleysConstructionWrittenOut) {
    auto reference = [](uint32_t seed, int x, int y, uint32_t i, uint32_t dim) {
        const uint32_t pixel = hash_combine(hash_combine(seed, uint32_t(x)), uint32_t(y) * 0x2545f491u + 1u);
        const uint32_t key = hash_combine(pixel, dim);
        const uint32_t index = owen_scramble(i, key);
        auto unit = [](uint32_t v) { return float(v >> 8) * 0x1p-24f; };
        return vec2(unit(owen_scramble(sobol_sample(index, 0), hash_combine(key, 0x68bc21ebu))),
                    unit(owen_scramble(sobol_sample(index, 1), hash_combine(key, 0x02e5be93u))));
    };
    uint32_t state = 12345;
    auto next = [&] { return state = state * 1664525u + 1013904223u; };
    for (int n = 0; n < 20000; ++n) {
        const uint32_t seed = next(), i = n < 10000 ? uint32_t(n) : next(), dim = next() % 64;
        const int x = int(next() % 4096), y = int(next() % 4096);
        Sampler s(seed);
        s.start(x, y, i);
        s.set_dimension(dim);
        const vec2 want = reference(seed, x, y, i, dim);
        ASSERT_EQ(s.get_2d_at(dim), want) << "seed " << seed << " index " << i << " dimension " << dim;
        ASSERT_EQ(s.get_1d(), want.x) << "seed " << seed << " index " << i << " dimension " << dim;
        ASSERT_EQ(s.get_2d(), reference(seed, x, y, i, dim + 1));
    }
}

TEST(Sampler, TwoDimensionsFormAStratifiedNet) {
    // The first 2^k samples of one pixel fall one per cell of every 2^i × 2^(k-i) grid
    // (a (0, k, 2)-net), after Owen scrambling and shuffling.
    for (int x = 0; x < 4; ++x) {
        Sampler s(42);
        const int k = 6, n = 1 << k;
        std::vector<vec2> pts;
        for (int i = 0; i < n; ++i) {
            s.start(x, 1, uint32_t(i));
            s.set_dimension(6);
            pts.push_back(s.get_2d());
        }
        for (int i = 0; i <= k; ++i) {
            const int nx = 1 << i, ny = 1 << (k - i);
            std::set<int> cells;
            for (const vec2& p : pts) {
                ASSERT_GE(p.x, 0.0f);
                ASSERT_LT(p.x, 1.0f);
                cells.insert(int(p.x * float(nx)) * ny + int(p.y * float(ny)));
            }
            EXPECT_EQ(int(cells.size()), n) << "grid " << nx << "x" << ny;
        }
    }
}

TEST(Sampler, OneDimensionIsStratifiedAndDecorrelatedAcrossPixels) {
    Sampler s(7);
    double mean = 0;
    std::set<int> first_sample_bins;
    for (int px = 0; px < 256; ++px) {
        s.start(px, 0, 0);
        const float v = s.get_1d();
        mean += double(v);
        first_sample_bins.insert(int(v * 16));
        // Sixteen samples of one pixel, one per sixteenth.
        std::set<int> strata;
        for (uint32_t i = 0; i < 16; ++i) {
            s.start(px, 0, i);
            strata.insert(int(s.get_1d() * 16));
        }
        EXPECT_EQ(strata.size(), 16u);
    }
    EXPECT_NEAR(mean / 256, 0.5, 0.05);
    EXPECT_EQ(first_sample_bins.size(), 16u);  // pixels do not share one pattern
}

TEST(Camera, CentreRayLooksAtTargetAndKeyframesInterpolate) {
    CameraDesc d;
    d.position = {1, 2, 3};
    d.look_at = {1, 2, 0};
    const Camera cam(d, 100, 50);
    const CameraRay r = cam.generate_ray({50, 25}, {0.5f, 0.5f});
    EXPECT_NEAR(r.direction.z, -1.0f, 1e-6f);
    // The top edge of the image is fov/2 above the axis.
    const CameraRay top = cam.generate_ray({50, 0}, {0.5f, 0.5f});
    EXPECT_NEAR(std::atan2(top.direction.y, -top.direction.z), 20.0f * kPi / 180.0f, 1e-5f);
    // Thin lens: rays from different lens points meet on the focus plane.
    d.aperture_radius = 0.2f;
    const Camera lens(d, 100, 50);
    const CameraRay a = lens.generate_ray({70, 10}, {0.1f, 0.2f}), b = lens.generate_ray({70, 10}, {0.9f, 0.7f});
    const vec3 pa = a.origin + a.direction * ((a.origin.z - 0.0f) / -a.direction.z);
    const vec3 pb = b.origin + b.direction * ((b.origin.z - 0.0f) / -b.direction.z);
    EXPECT_NEAR(glm::length(pa - pb), 0.0f, 1e-4f);
    EXPECT_GT(glm::length(a.origin - b.origin), 0.01f);

    CameraDesc k0, k1;
    k0.position = {0, 0, 5};
    k1.position = {10, 0, 5};
    k1.fov_degrees = 60;
    const CameraAnimation anim({{0, k0}, {10, k1}});
    EXPECT_NEAR(anim.at(2.5).position.x, 2.5f, 1e-6f);
    EXPECT_NEAR(anim.at(5).fov_degrees, 50.0f, 1e-5f);
    EXPECT_EQ(anim.at(-1).position.x, 0.0f);
    EXPECT_EQ(anim.at(99).position.x, 10.0f);
}

TEST(Diff, FlipIsZeroForIdenticalAndGrowsWithDifference) {
    const int w = 32, h = 32;
    std::vector<float> a(size_t(w * h * 3)), b;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) a[size_t((y * w + x) * 3 + c)] = 0.2f + 0.5f * float((x / 4 + y / 4) % 2);
    std::vector<float> e = flip_error_map(a, a, w, h);
    for (float v : e) EXPECT_EQ(v, 0.0f);
    auto mean_flip = [&](float delta) {
        b = a;
        for (float& v : b) v = std::min(1.0f, v + delta);
        const std::vector<float> m = flip_error_map(a, b, w, h);
        double s = 0;
        for (float v : m) s += double(v);
        return s / double(m.size());
    };
    const double small = mean_flip(0.02f), large = mean_flip(0.3f);
    EXPECT_GT(small, 0.0);
    EXPECT_LT(small, large);
    EXPECT_LE(large, 1.0);
    // Black against white is the largest colour difference FLIP knows, close to 1.
    std::vector<float> black(a.size(), 0.0f), white(a.size(), 1.0f);
    const std::vector<float> bw = flip_error_map(black, white, w, h);
    EXPECT_GT(bw[size_t(16 * w + 16)], 0.8f);
    // RMSE and PSNR of a constant offset.
    b = a;
    for (float& v : b) v += 0.1f;
    EXPECT_NEAR(rmse(a, b), 0.1, 1e-6);
    EXPECT_NEAR(psnr(a, b), 20.0, 1e-4);
}

}  // namespace
}  // namespace mstamp::render
