// OpenImageIO-backed image reading and EXR/PNG writing.
#include "render/image_io.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include "core/error.h"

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
    // The reader of the file's extension when there is one (no probing of every format).
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::create(path);
    if (in) {
        OIIO::ImageSpec opened;
        if (!in->open(path, opened)) throw Error(path, "cannot read image: " + in->geterror());
    } else {
        in = OIIO::ImageInput::open(path);
    }
    if (!in) throw Error(path, "cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw Error(path, "image has no pixels");
    if (double(spec.width) * double(spec.height) * double(spec.nchannels) > double(kMaxImageValues))
        throw Error(path, "image is " + std::to_string(spec.width) + "x" +
                              std::to_string(spec.height) + " with " +
                              std::to_string(spec.nchannels) + " channels, more than " +
                              std::to_string(kMaxImageValues) + " values");
    Image image;
    image.width = spec.width;
    image.height = spec.height;
    image.channels = spec.channelnames;
    image.is_float_source = spec.format.is_floating_point();
    image.pixels.resize(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
        throw Error(path, "cannot read pixels: " + in->geterror());
    for (const OIIO::ParamValue& p : spec.extra_attribs)
        image.metadata.emplace_back(p.name().string(), p.get_string());
    in->close();
    return image;
}

namespace {

// The temporary name keeps the extension so OpenImageIO picks the same format.
fs::path temporary_beside(const fs::path& path) {
    static std::atomic<unsigned> counter{0};
    return path.parent_path() / ("." + path.stem().string() + ".tmp" + std::to_string(::getpid()) + "_" +
                                 std::to_string(counter++) + path.extension().string());
}

void write_with_oiio(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc format,
                     const void* data) {
    const fs::path final_path(path);
    const fs::path tmp = temporary_beside(final_path);
    auto out = OIIO::ImageOutput::create(final_path.string());
    if (!out) throw Error(path, "no image writer for this extension: " + OIIO::geterror());
    bool ok = out->open(tmp.string(), spec) && out->write_image(format, data) && out->close();
    if (!ok) {
        const std::string message = out->geterror();
        std::error_code ec;
        fs::remove(tmp, ec);
        throw Error(path, "cannot write image: " + message);
    }
    std::error_code ec;
    fs::rename(tmp, final_path, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw Error(path, "cannot rename the temporary file: " + ec.message());
    }
}

}  // namespace

void write_exr(const std::string& path, const Image& image) {
    OIIO::ImageSpec spec(image.width, image.height, image.channel_count(), OIIO::TypeDesc::FLOAT);
    spec.channelnames = image.channels;
    // Every channel float, beauty included: half tops out at 65504 (a visible sun disk is
    // brighter) and would write Inf.
    spec.alpha_channel = image.channel("A");
    spec.z_channel = image.channel("Z");
    spec.attribute("compression", "zip");
    // OpenImageIO stamps the current time (capDate) unless DateTime is given: an empty one keeps
    // the file a function of the image alone, so reruns and farm renders are byte-identical.
    spec.attribute("DateTime", "");
    for (const auto& [key, value] : image.metadata) spec.attribute(key, value);
    write_with_oiio(path, spec, OIIO::TypeDesc::FLOAT, image.pixels.data());
}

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
    OIIO::ImageSpec spec(image.width, image.height, n, OIIO::TypeDesc::UINT8);
    if (n == 4) spec.alpha_channel = 3;
    write_with_oiio(path, spec, OIIO::TypeDesc::UINT8, bytes.data());
}

}  // namespace mstamp::render
