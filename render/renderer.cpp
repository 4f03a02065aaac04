// Tile scheduling, sample accumulation and AOV resolution.
#include "render/renderer.h"

#include <xmmintrin.h>
#include <pmmintrin.h>

#include <algorithm>
#include <atomic>
#include <chrono>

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

}  // namespace

Film render(const Scene& scene, RenderStats* stats) {
    Film film(scene.settings().width, scene.settings().height);
    render(scene, film, stats);
    return film;
}

void render(const Scene& scene, Film& film, RenderStats* stats) {
    const RenderSettings& s = scene.settings();
    const size_t pixel_count = size_t(s.width) * size_t(s.height);
    if (film.width != s.width || film.height != s.height || film.rgba.size() != 4 * pixel_count ||
        film.brush_id.size() != pixel_count ||
        film.stamp_coverage.size() != (s.cryptomatte ? pixel_count * kCryptomatteRanks : 0))
        film = Film(s.width, s.height, s.cryptomatte);
    const int tiles_x = (s.width + s.tile_size - 1) / s.tile_size;
    const int tiles_y = (s.height + s.tile_size - 1) / s.tile_size;
    const int tile_count = tiles_x * tiles_y;
    std::atomic<uint64_t> rays{0}, nans{0};
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<core::Progress> progress;
    if (s.show_progress) progress = std::make_unique<core::Progress>("render", int64_t(tile_count));

    tbb::parallel_for(tbb::blocked_range<int>(0, tile_count, 1), [&](const tbb::blocked_range<int>& range) {
        // Denormals cost far more than they are worth in shading; same mode on every worker,
        // and the thread's own mode back afterwards (the caller's arithmetic is not ours).
        const unsigned ftz = _MM_GET_FLUSH_ZERO_MODE(), daz = _MM_GET_DENORMALS_ZERO_MODE();
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        Sampler sampler(s.seed);
        std::vector<IdCoverage> stamp_counts, brush_counts;  // per pixel: id → number of samples
        uint64_t tile_rays = 0, tile_nans = 0;
        for (int tile = range.begin(); tile != range.end(); ++tile) {
            const int x0 = (tile % tiles_x) * s.tile_size, y0 = (tile / tiles_x) * s.tile_size;
            const int x1 = std::min(s.width, x0 + s.tile_size), y1 = std::min(s.height, y0 + s.tile_size);
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    vec3 sum(0.0f), albedo(0.0f), normal(0.0f);
                    float alpha = 0, nearest = std::numeric_limits<float>::infinity();
                    int stamp = -1, cluster = -1, brush = -1;
                    stamp_counts.clear();
                    brush_counts.clear();
                    int finite = 0;  // samples whose radiance counts (NaN/Inf ones are left out)
                    for (int i = 0; i < s.samples; ++i) {
                        sampler.start(x, y, uint32_t(i));
                        const PathResult r = trace_path(scene, vec2(float(x), float(y)), sampler);
                        tile_rays += r.rays;
                        if (is_finite(r.radiance)) {
                            sum += r.radiance;
                            ++finite;
                        } else {
                            ++tile_nans;
                        }
                        alpha += r.alpha;
                        albedo += r.albedo;
                        normal += r.normal;
                        if (r.has_hit && r.depth < nearest) {
                            nearest = r.depth;
                            stamp = r.stamp_id;
                            cluster = r.cluster_id;
                            brush = r.brush_id;
                        }
                        if (s.cryptomatte && r.has_hit) {
                            count_id(stamp_counts, r.stamp_id);
                            count_id(brush_counts, r.brush_id);
                        }
                    }
                    const float inv = 1.0f / float(s.samples);
                    const float inv_finite = finite > 0 ? 1.0f / float(finite) : 0.0f;
                    const size_t p = size_t(y) * size_t(s.width) + size_t(x);
                    for (int c = 0; c < 3; ++c) {
                        film.rgba[4 * p + size_t(c)] = sum[c] * inv_finite;
                        film.albedo[3 * p + size_t(c)] = albedo[c] * inv;
                        film.normal[3 * p + size_t(c)] = normal[c] * inv;
                    }
                    film.rgba[4 * p + 3] = alpha * inv;
                    film.depth[p] = nearest;
                    film.stamp_id[p] = float(stamp);
                    film.cluster_id[p] = float(cluster);
                    film.brush_id[p] = float(brush);
                    if (s.cryptomatte) {
                        store_ranks(stamp_counts, inv, &film.stamp_coverage[p * kCryptomatteRanks]);
                        store_ranks(brush_counts, inv, &film.brush_coverage[p * kCryptomatteRanks]);
                    }
                }
            if (progress) progress->advance(1);
        }
        rays += tile_rays;
        nans += tile_nans;
        _MM_SET_FLUSH_ZERO_MODE(ftz);
        _MM_SET_DENORMALS_ZERO_MODE(daz);
    });
    if (progress) progress->finish();
    if (stats) {
        stats->paths = uint64_t(s.width) * uint64_t(s.height) * uint64_t(s.samples);
        stats->rays = rays.load();
        stats->nan_samples = nans.load();
        stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
}

}  // namespace mstamp::render
