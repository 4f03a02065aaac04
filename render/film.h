// The rendered frame: beauty RGBA and the AOVs, and its conversion to EXR channels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/image_io.h"
#include "render/math.h"

namespace mstamp::render {

/// Ranks of (id, coverage) pairs kept per pixel for Cryptomatte.
inline constexpr size_t kCryptomatteRanks = 6;

/// One rank of a pixel's Cryptomatte: an id and the fraction of the pixel's samples whose
/// camera path stopped first on it (id -1: empty rank).
struct IdCoverage {
    int id = -1;
    float coverage = 0;
};

/// Per-pixel results. Beauty, albedo and N are means over the pixel's samples; Z is the nearest
/// first-hit view depth (+inf where nothing was hit); stamp_id and cluster_id come from that
/// nearest hit (-1 for none or base geometry).
struct Film {
    int width = 0, height = 0;
    std::vector<float> rgba;     ///< 4 per pixel
    std::vector<float> albedo;   ///< 3 per pixel
    std::vector<float> normal;   ///< 3 per pixel, world space
    std::vector<float> depth;    ///< 1 per pixel
    std::vector<float> stamp_id;
    std::vector<float> cluster_id;
    std::vector<float> brush_id;  ///< brush index of the nearest hit (-1 for none)
    std::vector<float> spp;       ///< samples the pixel took (all `samples` unless adaptive)
    /// With RenderSettings::cryptomatte: kCryptomatteRanks entries per pixel, by decreasing
    /// coverage (ties by increasing id), for stamp ids and brush ids; empty otherwise.
    std::vector<IdCoverage> stamp_coverage;
    std::vector<IdCoverage> brush_coverage;

    Film(int w, int h, bool has_cryptomatte = false);
    Film() = default;
};

/// What a render did: counts and time.
struct RenderStats {
    uint64_t paths = 0;        ///< samples taken over the film (camera paths)
    int passes = 0;            ///< adaptive sampling passes (1 without it)
    uint64_t rays = 0;
    uint64_t nan_samples = 0;  ///< samples whose radiance was NaN/Inf; they were left off the film
    double seconds = 0;
};

/// The film as EXR channels R G B A, albedo.R/G/B, N.X/Y/Z, Z, stamp_id, cluster_id, brush and,
/// with `spp_channel`, spp; with metadata (renderer, version, samples, seed, frame, seconds, NaN
/// samples, and with adaptive sampling its noise target and mean samples per pixel).
Image film_to_image(const Film& film, const RenderStats& stats, int samples, uint32_t seed, int frame,
                    float noise_target = 0, bool spp_channel = false);

/// The beauty channels only (R G B A).
Image beauty_image(const Film& film);

}  // namespace mstamp::render
