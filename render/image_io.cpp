// OpenImageIO-backed image reading and EXR/PNG writing.
#include "render/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>

#include <OpenImageIO/imageio.h>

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

Image read_image(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(path, "no such file");
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw Error(path, "cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw Error(path, "image has no pixels");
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
    spec.channelformats.clear();
    for (const std::string& c : image.channels) {
        const bool is_beauty = c == "R" || c == "G" || c == "B" || c == "A";
        spec.channelformats.push_back(is_beauty ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    }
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
