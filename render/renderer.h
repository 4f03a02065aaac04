// Rendering a scene into a film: tiles in parallel, deterministic for any thread count.
#pragma once

#include "render/film.h"
#include "render/scene.h"

namespace mstamp::render {

/// Renders `scene` with its settings.

/// Adaptive sampling (settings.noise_target > 0): every pixel first takes
/// first_pass_samples(settings) samples; then, pass by pass, the pixels still active double
/// their count, up to settings.samples. After a pass a pixel's relative error is the standard
/// error of its mean intensity (the RGB mean: the sample variance of its samples over their
/// count, square-rooted) over max(mean intensity, 0.05), and what decides is the RMS of that
/// over the pixel's 3×3 neighbourhood (which steadies an estimate from few samples). A pixel
/// whose pooled error is at most the target stops for good. Film::spp records what each
/// pixel took; a pixel is exactly what a fixed render at its own count gives.
int first_pass_samples(const RenderSettings& settings);

/// Renders `scene` with its settings (above). Tiles run in parallel with TBB (as many threads as the
/// current TBB limit allows); every pixel's samples depend only on (seed, pixel, sample), so
/// the film is bit-identical for any thread count. NaN/Inf sample radiance is left off the film
/// and out of its pixel's divisor (the pixel averages its finite samples), counted in `stats`;
/// the calling and worker threads' flush-to-zero and denormals-are-zero modes are restored. Shows a progress bar on a terminal when settings.show_progress.
Film render(const Scene& scene, RenderStats* stats = nullptr);

/// As above, into `film`, reusing its memory when it already has the scene's resolution
/// (every pixel is overwritten).
void render(const Scene& scene, Film& film, RenderStats* stats = nullptr);

}  // namespace mstamp::render
