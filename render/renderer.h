// Rendering a scene into a film: tiles in parallel, deterministic for any thread count.
#pragma once

#include "render/film.h"
#include "render/scene.h"

namespace mstamp::render {

/// Renders `scene` with its settings. Tiles run in parallel with TBB (as many threads as the
/// current TBB limit allows); every pixel's samples depend only on (seed, pixel, sample), so
/// the film is bit-identical for any thread count. NaN/Inf sample radiance is left off the film
/// and out of its pixel's divisor (the pixel averages its finite samples), counted in `stats`;
/// the calling and worker threads' flush-to-zero and denormals-are-zero modes are restored. Shows a progress bar on a terminal when settings.show_progress.
Film render(const Scene& scene, RenderStats* stats = nullptr);

/// As above, into `film`, reusing its memory when it already has the scene's resolution
/// (every pixel is overwritten).
void render(const Scene& scene, Film& film, RenderStats* stats = nullptr);

}  // namespace mstamp::render
