// Image comparison: RMSE, PSNR and FLIP (Andersson et al. 2020, "FLIP: A Difference Evaluator
// for Alternating Images"), the metric of the golden-image tests and `mstamp diff`.
#pragma once

#include <string>
#include <vector>

#include "render/image_io.h"

namespace mstamp::render {

/// FLIP viewing conditions: pixels per degree of visual angle (the paper's default 67 is a
/// 0.7 m wide 4K monitor seen from 0.7 m).
struct FlipOptions {
    float pixels_per_degree = 67.0f;
};

/// The LDR-FLIP error map of two linear RGB images (w × h × 3 floats, clamped to [0,1] before
/// comparison): per pixel in [0, 1]. `reference` and `test` must have the same size.
std::vector<float> flip_error_map(const std::vector<float>& reference, const std::vector<float>& test, int width,
                                  int height, const FlipOptions& options = {});

/// The values of `channels` of `image` (w × h × channels.size()); throws mstamp::Error naming
/// `where` when a channel is missing.
std::vector<float> select_channels(const Image& image, const std::vector<std::string>& channels,
                                   const std::string& where);

/// Root mean square difference over all values; identical non-finite values count as equal.
double rmse(const std::vector<float>& a, const std::vector<float>& b);
/// Peak signal-to-noise ratio in dB for peak 1 (infinity for identical images).
double psnr(const std::vector<float>& a, const std::vector<float>& b);

/// An sRGB heat map of per-pixel errors in [0, 1] (magma-like ramp), as an Image with R G B.
Image error_heatmap(const std::vector<float>& errors, int width, int height);

}  // namespace mstamp::render
