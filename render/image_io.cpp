// OpenImageIO-backed image reading and EXR/PNG writing.
#include "render/image_io.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include "core/error.h"
#include "core/module_loader.h"
#include "render/display.h"
#include "render/image_backend.h"

namespace mstamp::render {

namespace fs = std::filesystem;

int Image::channel(const std::string& name) const {
    for (size_t i = 0; i < channels.size(); ++i)
        if (channels[i] == name) return int(i);
    return -1;
}

float linear_to_srgb(float x) {
    x = std::clamp(x, 0.0f, 1.0f);
    return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float x) {
    return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

namespace {

/// The OpenImageIO module, loaded on first use from beside this library (libmstamp_render.so).
const ImageBackend& backend() {
    static const ImageBackend* const loaded = [] {
        using Entry = const ImageBackend* (*)();
        return reinterpret_cast<Entry>(core::module_entry(reinterpret_cast<const void*>(&srgb_to_linear),
                                                          "libmstamp_oiio.so", "mstamp_image_backend", "image"))();
    }();
    return *loaded;
}

}  // namespace

namespace {

/// Checks the attribute sizes of an OpenEXR file's header(s) against the file's length before
/// OpenEXR reads it: OpenEXR allocates whatever size a header claims, so a few corrupt bytes
/// could make it allocate gigabytes. Throws mstamp::Error naming the file; files that are not
/// OpenEXR (other magic number) are left to their reader.
void check_exr_header(const std::string& path) {
    std::error_code ec;
    const uintmax_t file_size = fs::file_size(path, ec);
    if (ec) return;  // the reader reports it
    // Headers are small: the first 16 MiB hold them (a longer one is not checked past that).
    std::string bytes(size_t(std::min<uintmax_t>(file_size, uintmax_t(1) << 24)), '\0');
    std::ifstream in(path, std::ios::binary);
    in.read(bytes.data(), std::streamsize(bytes.size()));
    if (bytes.size() < 8 || bytes.compare(0, 4, "\x76\x2f\x31\x01") != 0) return;
    const bool multipart = (uint8_t(bytes[5]) & 0x10) != 0;
    size_t at = 8;
    auto name = [&]() {
        const size_t end = bytes.find('\0', at);
        if (end == std::string::npos && bytes.size() < file_size) return std::string("?");
        if (end == std::string::npos || end - at > 255) throw Error(path, "corrupt OpenEXR header");
        std::string n = bytes.substr(at, end - at);
        at = end + 1;
        return n;
    };
    for (int header = 0;; ++header) {
        if (header > 0 && (!multipart || (at < bytes.size() && bytes[at] == '\0'))) return;
        for (;;) {
            if (name().empty()) break;  // the end of this header
            (void)name();               // the attribute's type
            if (at + 4 > bytes.size()) {
                if (bytes.size() < file_size) return;  // past what was read
                throw Error(path, "corrupt OpenEXR header (truncated)");
            }
            uint32_t size = 0;
            for (int i = 3; i >= 0; --i) size = (size << 8) | uint8_t(bytes[at + size_t(i)]);
            at += 4;
            if (size > file_size - at)
                throw Error(path, "corrupt OpenEXR header: an attribute of " +
                                      std::to_string(size) + " bytes in a file of " +
                                      std::to_string(file_size));
            at += size;
            if (at >= bytes.size()) return;  // past what was read (a huge attribute)
        }
        if (header > 1024) throw Error(path, "corrupt OpenEXR header (too many parts)");
    }
}

}  // namespace

Image read_image(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(path, "no such file");
    check_exr_header(path);
    return backend().read(path);
}

void write_png(const std::string& path, const Image& image, const DisplayTransform& view) {
    const int r = image.channel("R"), g = image.channel("G"), b = image.channel("B"), a = image.channel("A");
    if (r < 0 || g < 0 || b < 0) throw Error(path, "a PNG preview needs R, G and B channels");
    const int n = a >= 0 ? 4 : 3;
    const size_t pixels = size_t(image.width) * size_t(image.height);
    std::vector<float> rgb(pixels * 3);
    for (size_t i = 0; i < pixels; ++i)
        for (int c = 0; c < 3; ++c) {
            const float v = image.pixels[i * image.channels.size() + size_t(c == 0 ? r : c == 1 ? g : b)];
            rgb[3 * i + size_t(c)] = std::isfinite(v) ? v : 0.0f;
        }
    view.apply(rgb.data(), pixels);
    std::vector<unsigned char> bytes(pixels * size_t(n));
    for (size_t i = 0; i < pixels; ++i) {
        for (int c = 0; c < 3; ++c)
            bytes[i * size_t(n) + size_t(c)] =
                static_cast<unsigned char>(std::lround(std::clamp(rgb[3 * i + size_t(c)], 0.0f, 1.0f) * 255.0f));
        if (n == 4) {
            const float v = image.pixels[i * image.channels.size() + size_t(a)];
            bytes[i * 4 + 3] = static_cast<unsigned char>(std::lround(std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) * 255.0f : 0.0f));
        }
    }
    backend().write_8bit(path, image.width, image.height, n, bytes.data());
}

void write_exr(const std::string& path, const Image& image) { backend().write_exr(path, image); }

void write_png_srgb(const std::string& path, const Image& image) {
    const int r = image.channel("R"), g = image.channel("G"), b = image.channel("B"), a = image.channel("A");
    if (r < 0 || g < 0 || b < 0) throw Error(path, "a PNG preview needs R, G and B channels");
    const int n = a >= 0 ? 4 : 3;
    std::vector<unsigned char> bytes(size_t(image.width) * size_t(image.height) * size_t(n));
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            unsigned char* px = &bytes[(size_t(y) * size_t(image.width) + size_t(x)) * size_t(n)];
            const int src[4] = {r, g, b, a};
            for (int c = 0; c < n; ++c) {
                float v = image.at(x, y, src[c]);
                if (!std::isfinite(v)) v = 0;
                v = c == 3 ? std::clamp(v, 0.0f, 1.0f) : linear_to_srgb(v);
                px[c] = static_cast<unsigned char>(std::lround(v * 255.0f));
            }
        }
    backend().write_8bit(path, image.width, image.height, n, bytes.data());
}

}  // namespace mstamp::render
