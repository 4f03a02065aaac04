// Film storage and its channel layout in EXR files.
#include "render/film.h"

#include <cstdio>

namespace mstamp::render {

Film::Film(int w, int h, bool has_cryptomatte) : width(w), height(h) {
    const size_t n = size_t(w) * size_t(h);
    rgba.assign(4 * n, 0.0f);
    albedo.assign(3 * n, 0.0f);
    normal.assign(3 * n, 0.0f);
    depth.assign(n, std::numeric_limits<float>::infinity());
    stamp_id.assign(n, -1.0f);
    cluster_id.assign(n, -1.0f);
    brush_id.assign(n, -1.0f);
    spp.assign(n, 0.0f);
    if (has_cryptomatte) {
        stamp_coverage.assign(n * kCryptomatteRanks, IdCoverage{});
        brush_coverage.assign(n * kCryptomatteRanks, IdCoverage{});
    }
}

Image beauty_image(const Film& film) {
    Image image;
    image.width = film.width;
    image.height = film.height;
    image.channels = {"R", "G", "B", "A"};
    image.pixels = film.rgba;
    return image;
}

Image film_to_image(const Film& film, const RenderStats& stats, int samples, uint32_t seed, int frame,
                    float noise_target, bool spp_channel) {
    Image image;
    image.width = film.width;
    image.height = film.height;
    image.channels = {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B", "N.X", "N.Y", "N.Z",
                      "Z", "stamp_id", "cluster_id", "brush"};
    if (spp_channel) image.channels.push_back("spp");
    const size_t n = size_t(film.width) * size_t(film.height);
    image.pixels.resize(n * image.channels.size());
    for (size_t i = 0; i < n; ++i) {
        float* px = &image.pixels[i * image.channels.size()];
        for (int c = 0; c < 4; ++c) px[c] = film.rgba[4 * i + size_t(c)];
        for (int c = 0; c < 3; ++c) px[4 + c] = film.albedo[3 * i + size_t(c)];
        for (int c = 0; c < 3; ++c) px[7 + c] = film.normal[3 * i + size_t(c)];
        px[10] = film.depth[i];
        px[11] = film.stamp_id[i];
        px[12] = film.cluster_id[i];
        px[13] = film.brush_id[i];
        if (spp_channel) px[14] = film.spp[i];
    }
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.3f", stats.seconds);
    image.metadata = {{"Software", "mstamp 0.1.0"},
                      {"mstamp:renderer", "mstamp path tracer (Embree 3)"},
                      {"mstamp:version", "0.1.0"},
                      {"mstamp:samples", std::to_string(samples)},
                      {"mstamp:seed", std::to_string(seed)},
                      {"mstamp:frame", std::to_string(frame)},
                      {"mstamp:seconds", seconds},
                      {"mstamp:nan_samples", std::to_string(stats.nan_samples)}};
    if (noise_target > 0) {
        char target[32], mean[32];
        std::snprintf(target, sizeof target, "%g", double(noise_target));
        std::snprintf(mean, sizeof mean, "%.2f", n ? double(stats.paths) / double(n) : 0.0);
        image.metadata.push_back({"mstamp:noise_target", target});
        image.metadata.push_back({"mstamp:mean_spp", mean});
    }
    return image;
}

}  // namespace mstamp::render
