// Tile scheduling, sample accumulation and AOV resolution.
#include "render/renderer.h"

#include <xmmintrin.h>
#include <pmmintrin.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/progress.h"
#include "render/integrator.h"

namespace mstamp::render {

namespace {

// Adds one sample to the count of `id` (ids < 0, base geometry and background, are not counted).
void count_id(std::vector<IdCoverage>& counts, int id) {
    if (id < 0) return;
    for (IdCoverage& c : counts)
        if (c.id == id) {
            c.coverage += 1;
            return;
        }
    counts.push_back(IdCoverage{id, 1.0f});
}

// The kCryptomatteRanks largest counts, by decreasing count then increasing id, scaled by
// `inv` (one over the sample count) into coverage; the rest of `out` is emptied.
void store_ranks(std::vector<IdCoverage>& counts, float inv, IdCoverage* out) {
    std::sort(counts.begin(), counts.end(), [](const IdCoverage& a, const IdCoverage& b) {
        return a.coverage != b.coverage ? a.coverage > b.coverage : a.id < b.id;
    });
    for (size_t r = 0; r < kCryptomatteRanks; ++r)
        out[r] = r < counts.size() ? IdCoverage{counts[r].id, counts[r].coverage * inv} : IdCoverage{};
}

/// A pixel's running sums over the samples it has taken, in sample order (so a pixel that took
/// n samples holds exactly what a fixed n-sample render sums), and the sum of squares of each
/// finite sample's intensity (its RGB mean) for the error estimate.
struct PixelSums {
    vec3 sum{0.0f}, albedo{0.0f}, normal{0.0f};
    double sum_sq = 0;
    int finite = 0;  // samples whose radiance counts (NaN/Inf ones are left out)
    int taken = 0;
    float alpha = 0, nearest = std::numeric_limits<float>::infinity();
    int stamp = -1, cluster = -1, brush = -1;
};

/// The error of a pixel is relative to its intensity, or to this where it is darker.
constexpr double kIntensityFloor = 0.05;

/// A pixel's mean intensity (the RGB mean of its finite samples).
double intensity(const PixelSums& p) {
    return p.finite > 0 ? double(p.sum.x + p.sum.y + p.sum.z) / (3.0 * p.finite) : 0.0;
}

/// The variance of a pixel's mean intensity, from its samples' sample variance.
double variance_of_mean(const PixelSums& p) {
    if (p.finite < 2) return std::numeric_limits<double>::infinity();
    const double n = p.finite, mean = intensity(p);
    return std::max(0.0, (p.sum_sq - n * mean * mean) / (n - 1)) / n;
}

}  // namespace

int first_pass_samples(const RenderSettings& s) {
    if (s.noise_target <= 0) return s.samples;
    return std::clamp(s.min_samples > 0 ? s.min_samples : std::max(8, s.samples / 16), 1, s.samples);
}

Film render(const Scene& scene, RenderStats* stats) {
    Film film(scene.settings().width, scene.settings().height);
    render(scene, film, stats);
    return film;
}

void render(const Scene& scene, Film& film, RenderStats* stats) {
    const RenderSettings& s = scene.settings();
    const size_t pixel_count = size_t(s.width) * size_t(s.height);
    if (film.width != s.width || film.height != s.height || film.rgba.size() != 4 * pixel_count ||
        film.brush_id.size() != pixel_count || film.spp.size() != pixel_count ||
        film.stamp_coverage.size() != (s.cryptomatte ? pixel_count * kCryptomatteRanks : 0))
        film = Film(s.width, s.height, s.cryptomatte);
    const int tiles_x = (s.width + s.tile_size - 1) / s.tile_size;
    const int tiles_y = (s.height + s.tile_size - 1) / s.tile_size;
    const int tile_count = tiles_x * tiles_y;
    std::atomic<uint64_t> rays{0}, nans{0}, paths{0};
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<core::Progress> progress;
    if (s.show_progress) progress = std::make_unique<core::Progress>("render", int64_t(tile_count));

    // Every pixel takes samples 0 .. `target` - 1 of its own sequence, pass by pass; a pass
    // samples only the pixels still active. Without a noise target there is one pass of
    // `samples`. A sample depends only on (seed, pixel, index), so passes, tiles and threads
    // change nothing in a pixel's value: it is the fixed render's at its own sample count.
    // Sums are kept from pass to pass only when there is more than one.
    int target = first_pass_samples(s), passes = 0;
    const bool adaptive = target < s.samples;
    std::vector<PixelSums> sums(adaptive ? pixel_count : 0);
    std::vector<uint8_t> active(pixel_count, 1);
    std::vector<std::vector<IdCoverage>> stamp_counts, brush_counts;  // per pixel: id → samples
    if (s.cryptomatte && adaptive) {
        stamp_counts.resize(pixel_count);
        brush_counts.resize(pixel_count);
    }
    for (;;) {
        ++passes;
        tbb::parallel_for(tbb::blocked_range<int>(0, tile_count, 1), [&](const tbb::blocked_range<int>& range) {
            // Denormals cost far more than they are worth in shading; same mode on every worker,
            // and the thread's own mode back afterwards (the caller's arithmetic is not ours).
            const unsigned ftz = _MM_GET_FLUSH_ZERO_MODE(), daz = _MM_GET_DENORMALS_ZERO_MODE();
            _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
            _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
            Sampler sampler(s.seed);
            uint64_t tile_rays = 0, tile_nans = 0, tile_paths = 0;
            PixelSums one_pass;
            std::vector<IdCoverage> one_pass_stamps, one_pass_brushes;
            for (int tile = range.begin(); tile != range.end(); ++tile) {
                const int x0 = (tile % tiles_x) * s.tile_size, y0 = (tile / tiles_x) * s.tile_size;
                const int x1 = std::min(s.width, x0 + s.tile_size), y1 = std::min(s.height, y0 + s.tile_size);
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x) {
                        const size_t p = size_t(y) * size_t(s.width) + size_t(x);
                        if (!active[p]) continue;
                        PixelSums& px = adaptive ? sums[p] : (one_pass = PixelSums{});
                        std::vector<IdCoverage>& stamp_count = adaptive && s.cryptomatte ? stamp_counts[p] : one_pass_stamps;
                        std::vector<IdCoverage>& brush_count = adaptive && s.cryptomatte ? brush_counts[p] : one_pass_brushes;
                        if (!adaptive) {
                            one_pass_stamps.clear();
                            one_pass_brushes.clear();
                        }
                        for (int i = px.taken; i < target; ++i) {
                            sampler.start(x, y, uint32_t(i));
                            const PathResult r = trace_path(scene, vec2(float(x), float(y)), sampler);
                            tile_rays += r.rays;
                            if (is_finite(r.radiance)) {
                                px.sum += r.radiance;
                                ++px.finite;
                                const double v = (double(r.radiance.x) + double(r.radiance.y) + double(r.radiance.z)) / 3.0;
                                px.sum_sq += v * v;
                            } else {
                                ++tile_nans;
                            }
                            px.alpha += r.alpha;
                            px.albedo += r.albedo;
                            px.normal += r.normal;
                            if (r.has_hit && r.depth < px.nearest) {
                                px.nearest = r.depth;
                                px.stamp = r.stamp_id;
                                px.cluster = r.cluster_id;
                                px.brush = r.brush_id;
                            }
                            if (s.cryptomatte && r.has_hit) {
                                count_id(stamp_count, r.stamp_id);
                                count_id(brush_count, r.brush_id);
                            }
                        }
                        tile_paths += uint64_t(target - px.taken);
                        px.taken = target;
                        const float inv = 1.0f / float(px.taken);
                        const float inv_finite = px.finite > 0 ? 1.0f / float(px.finite) : 0.0f;
                        for (int c = 0; c < 3; ++c) {
                            film.rgba[4 * p + size_t(c)] = px.sum[c] * inv_finite;
                            film.albedo[3 * p + size_t(c)] = px.albedo[c] * inv;
                            film.normal[3 * p + size_t(c)] = px.normal[c] * inv;
                        }
                        film.rgba[4 * p + 3] = px.alpha * inv;
                        film.depth[p] = px.nearest;
                        film.stamp_id[p] = float(px.stamp);
                        film.cluster_id[p] = float(px.cluster);
                        film.brush_id[p] = float(px.brush);
                        film.spp[p] = float(px.taken);
                        if (s.cryptomatte) {
                            // Sorting in place keeps the counts for the next pass.
                            store_ranks(stamp_count, inv, &film.stamp_coverage[p * kCryptomatteRanks]);
                            store_ranks(brush_count, inv, &film.brush_coverage[p * kCryptomatteRanks]);
                        }
                    }
                if (progress && passes == 1) progress->advance(1);
            }
            rays += tile_rays;
            nans += tile_nans;
            paths += tile_paths;
            _MM_SET_FLUSH_ZERO_MODE(ftz);
            _MM_SET_DENORMALS_ZERO_MODE(daz);
        });
        if (target >= s.samples) break;
        // The next pass: pixels whose relative error, as an RMS over their 3×3 neighbourhood
        // (which steadies the estimate from few samples), is above the target. A pixel that
        // stops is done for good.
        std::vector<double> error2(pixel_count);
        tbb::parallel_for(size_t(0), pixel_count, [&](size_t p) {
            error2[p] = variance_of_mean(sums[p]) / std::pow(std::max(intensity(sums[p]), kIntensityFloor), 2);
        });
        std::atomic<bool> any{false};
        tbb::parallel_for(0, s.height, [&](int y) {
            for (int x = 0; x < s.width; ++x) {
                const size_t p = size_t(y) * size_t(s.width) + size_t(x);
                if (!active[p]) continue;
                double e2 = 0;
                int k = 0;
                for (int dy = std::max(0, y - 1); dy <= std::min(s.height - 1, y + 1); ++dy)
                    for (int dx = std::max(0, x - 1); dx <= std::min(s.width - 1, x + 1); ++dx) {
                        e2 += error2[size_t(dy) * size_t(s.width) + size_t(dx)];
                        ++k;
                    }
                active[p] = std::sqrt(e2 / k) > double(s.noise_target);
                if (active[p]) any = true;
            }
        });
        if (!any) break;
        target = std::min(2 * target, s.samples);
    }
    if (progress) progress->finish();
    if (stats) {
        stats->paths = paths.load();
        stats->passes = passes;
        stats->rays = rays.load();
        stats->nan_samples = nans.load();
        stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
}

}  // namespace mstamp::render
