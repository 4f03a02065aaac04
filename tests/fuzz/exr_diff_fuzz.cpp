// libFuzzer target: the EXR path of `mstamp diff` — the image reader, channel selection and the
// FLIP, RMSE and heat-map code — on an image compared with itself (which must give zero).
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "render/image_diff.h"
#include "render/image_io.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

namespace fs = std::filesystem;

fs::path g_path;

void remove_file() {
    std::error_code ec;
    fs::remove(g_path, ec);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    g_path = fs::temp_directory_path() / ("mstamp_exr_fuzz_" + std::to_string(::getpid()) + ".exr");
    std::atexit(remove_file);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mstamp;
    {
        std::ofstream out(g_path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    fuzz::expect_loaded_or_error([&] {
        const render::Image image = render::read_image(g_path.string());
        const std::vector<float> rgb =
            render::select_channels(image, {"R", "G", "B"}, g_path.string());
        const std::vector<float> errors =
            render::flip_error_map(rgb, rgb, image.width, image.height);
        for (float e : errors) MSTAMP_CHECK(e == 0.0f || std::isnan(e));
        MSTAMP_CHECK(render::rmse(rgb, rgb) == 0.0);
        (void)render::psnr(rgb, rgb);
        (void)render::error_heatmap(errors, image.width, image.height);
    });
    return 0;
}
