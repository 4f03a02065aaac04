// Size limits of a render (scene files and the command line check them before any work): a
// request beyond them would exhaust memory or overflow pixel and sample counts.
#pragma once

#include <string>

namespace mstamp::scenes {

/// Largest image side, in pixels.
constexpr int kMaxImageSide = 16384;
/// Largest image, in pixels (8K UHD, 7680×4320, fits; the film and its AOVs then take ~5 GB).
constexpr long long kMaxImagePixels = 1LL << 25;
/// Largest number of samples per pixel.
constexpr int kMaxSamples = 65536;
/// Largest number of frames one command may be asked for (a simulation, a turntable).
constexpr int kMaxFrameCount = 1000000;

/// Empty when `width` × `height` is within the limits, else why not ("is 100000x100000: each
/// side must be in [1, 16384] and the image at most 33554432 pixels").
inline std::string check_image_size(long long width, long long height) {
    if (width >= 1 && height >= 1 && width <= kMaxImageSide && height <= kMaxImageSide &&
        width * height <= kMaxImagePixels)
        return "";
    return "is " + std::to_string(width) + "x" + std::to_string(height) +
           ": each side must be in [1, " + std::to_string(kMaxImageSide) +
           "] and the image at most " + std::to_string(kMaxImagePixels) + " pixels";
}

}  // namespace mstamp::scenes
