// Reading and writing images through OpenImageIO: EXR with named channels, sRGB PNG previews.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace mstamp::render {

/// A float image with named, interleaved channels and string metadata.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::string> channels;
    std::vector<float> pixels;  ///< row-major, top row first, channels interleaved
    std::vector<std::pair<std::string, std::string>> metadata;
    bool is_float_source = true;  ///< the file stores floats (else integers, usually sRGB-encoded)

    int channel_count() const { return int(channels.size()); }
    /// Index of channel `name`, or -1.
    int channel(const std::string& name) const;
    float at(int x, int y, int c) const {
        return pixels[(size_t(y) * size_t(width) + size_t(x)) * channels.size() + size_t(c)];
    }
};

/// Largest image read_image() accepts, in values (pixels × channels; 4 GiB of floats).
constexpr size_t kMaxImageValues = size_t(1) << 30;

/// Reads any image OpenImageIO understands as float; throws mstamp::Error naming `path`. A file
/// whose extension names a format is read by that format's reader only (a broken .exr is an
/// error, not a search through every other format); an image beyond kMaxImageValues is refused
/// before its pixels are allocated.
Image read_image(const std::string& path);

/// Writes an OpenEXR file, ZIP compressed, every channel 32-bit float (beauty included),
/// `image.metadata` as string attributes. No time stamp (unless the metadata has DateTime): the
/// same image gives the same bytes. Written to a temporary beside `path` and renamed.
void write_exr(const std::string& path, const Image& image);

/// Writes an 8-bit sRGB PNG of the R, G, B (and A when present) channels, clamped to [0, 1].
/// Written to a temporary beside `path` and renamed.
void write_png_srgb(const std::string& path, const Image& image);

/// The linear → sRGB transfer function.
float linear_to_srgb(float x);
/// The sRGB → linear transfer function.
float srgb_to_linear(float x);

}  // namespace mstamp::render
