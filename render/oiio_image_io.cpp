// The OpenImageIO module of image I/O (see render/image_backend.h): reading any image as float,
// writing EXR and 8-bit images through a temporary renamed when complete.
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "render/image_backend.h"

namespace mstamp::render {
namespace {

namespace fs = std::filesystem;

/// The largest ratio of pixel bytes to file bytes a real image reaches (deflate's limit is
/// about 1032:1; RLE, PIZ, B44 and DWA compress less).
constexpr double kMaxCompression = 2048.0;

Image read_any(const std::string& path) {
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
    // No image format compresses pixels by much more than deflate's ~1000:1: a header whose
    // pixels the file could not hold is corrupt, refused before any reader allocates them
    // (OpenImageIO's scanline reader sizes its buffers from the header).
    std::error_code ec;
    const double file_bytes = double(fs::file_size(path, ec));
    const double pixel_bytes = double(spec.image_bytes());
    if (!ec && pixel_bytes > kMaxCompression * file_bytes + 65536.0)
        throw Error(path, "header claims " + std::to_string(spec.width) + "x" +
                              std::to_string(spec.height) + " pixels with " +
                              std::to_string(spec.nchannels) + " channels (" +
                              std::to_string(uint64_t(pixel_bytes)) + " bytes), more than the file's " +
                              std::to_string(uint64_t(file_bytes)) + " bytes can hold");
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

// Image::channel lives in libmstamp_render, which this module does not link.
int index_of(const Image& image, const std::string& name) {
    for (size_t i = 0; i < image.channels.size(); ++i)
        if (image.channels[i] == name) return int(i);
    return -1;
}

void write_exr_file(const std::string& path, const Image& image) {
    OIIO::ImageSpec spec(image.width, image.height, image.channel_count(), OIIO::TypeDesc::FLOAT);
    spec.channelnames = image.channels;
    // Every channel float, beauty included: half tops out at 65504 (a visible sun disk is
    // brighter) and would write Inf.
    spec.alpha_channel = index_of(image, "A");
    spec.z_channel = index_of(image, "Z");
    spec.attribute("compression", "zip");
    // OpenImageIO stamps the current time (capDate) unless DateTime is given: an empty one keeps
    // the file a function of the image alone, so reruns and farm renders are byte-identical.
    spec.attribute("DateTime", "");
    // The renderer works in linear Rec.709 / sRGB primaries, D65 white (red, green, blue, white xy).
    static const float kRec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), kRec709);
    for (const auto& [key, value] : image.metadata) spec.attribute(key, value);
    write_with_oiio(path, spec, OIIO::TypeDesc::FLOAT, image.pixels.data());
}

void write_8bit(const std::string& path, int width, int height, int channels,
                const unsigned char* pixels) {
    OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
    if (channels == 4) spec.alpha_channel = 3;
    write_with_oiio(path, spec, OIIO::TypeDesc::UINT8, pixels);
}

}  // namespace
}  // namespace mstamp::render

extern "C" const mstamp::render::ImageBackend* mstamp_image_backend() {
    static const mstamp::render::ImageBackend backend{mstamp::render::read_any, mstamp::render::write_exr_file,
                                                      mstamp::render::write_8bit};
    return &backend;
}
