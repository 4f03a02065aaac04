// mstamp diff: compares two images by FLIP, RMSE or PSNR; exit 1 when over the threshold.
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "render/display.h"
#include "render/image_diff.h"
#include "render/image_io.h"
#include "tools/commands.h"

namespace mstamp::tools {

const char* const kDiffHelp =
    "usage: mstamp diff A.exr B.exr [--metric flip|rmse|psnr] [--max X] [--channels C,C,...]\n"
    "                   [--ppd PIXELS_PER_DEGREE] [--heatmap OUT.png [--ocio CONFIG|$OCIO] [--display D] [--view V]]\n\n"
    "Compares image B against reference A over the chosen channels (default R,G,B).\n"
    "  flip  mean LDR-FLIP error (Andersson et al. 2020) of the linear RGB values clamped to\n"
    "        [0,1]; needs exactly three channels; 0 is identical, 1 is maximally different\n"
    "  rmse  root mean square difference over all chosen values\n"
    "  psnr  peak signal-to-noise ratio in dB (peak 1); --max is then a minimum\n"
    "--heatmap writes the per-pixel error (FLIP, or the RMSE over channels) as a PNG, through the\n"
    "OpenColorIO display/view of --ocio (a config file, or $OCIO) or else the built-in view.\n"
    "Exit codes: 0 within --max (or no --max), 1 over --max, 2 bad input.\n";

namespace {

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

}  // namespace

int run_diff(Args& args) {
    const std::string path_a = args.positional(0, "A.exr");
    const std::string path_b = args.positional(1, "B.exr");
    const std::string metric = args.get("metric").value_or("flip");
    const std::optional<double> max = args.number("max");
    const std::vector<std::string> channels = split(args.get("channels").value_or("R,G,B"));
    const double ppd = args.number("ppd", 67.0);
    const std::optional<std::string> heatmap = args.get("heatmap");
    render::DisplayDesc display_desc;
    display_desc.where = "mstamp diff --ocio/--display/--view";
    display_desc.config = args.get("ocio").value_or("");
    display_desc.display = args.get("display").value_or("");
    display_desc.view = args.get("view").value_or("");
    args.finish(2);
    const std::unique_ptr<render::DisplayTransform> view = render::make_display(display_desc);
    if (metric != "flip" && metric != "rmse" && metric != "psnr")
        args.fail("--metric must be flip, rmse or psnr, got '" + metric + "'");
    if (channels.empty()) args.fail("--channels names no channel");
    if (!(ppd > 0)) args.fail("--ppd must be > 0");

    const render::Image a = render::read_image(path_a);
    const render::Image b = render::read_image(path_b);
    if (a.width != b.width || a.height != b.height)
        throw Error(path_b, "is " + std::to_string(b.width) + "x" + std::to_string(b.height) + ", " + path_a +
                                " is " + std::to_string(a.width) + "x" + std::to_string(a.height));
    const std::vector<float> va = render::select_channels(a, channels, path_a);
    const std::vector<float> vb = render::select_channels(b, channels, path_b);
    const size_t pixels = size_t(a.width) * size_t(a.height);

    double value;
    std::vector<float> per_pixel(pixels);
    if (metric == "flip") {
        if (channels.size() != 3) args.fail("--metric flip needs exactly three colour channels");
        per_pixel = render::flip_error_map(va, vb, a.width, a.height, {float(ppd)});
        double sum = 0;
        for (float e : per_pixel) sum += double(e);
        value = sum / double(pixels);
    } else {
        value = metric == "rmse" ? render::rmse(va, vb) : render::psnr(va, vb);
        const size_t n = channels.size();
        for (size_t p = 0; p < pixels; ++p) {
            const std::vector<float> pa(va.begin() + ptrdiff_t(p * n), va.begin() + ptrdiff_t((p + 1) * n));
            const std::vector<float> pb(vb.begin() + ptrdiff_t(p * n), vb.begin() + ptrdiff_t((p + 1) * n));
            per_pixel[p] = float(std::min(1.0, render::rmse(pa, pb)));
        }
    }
    if (heatmap) render::write_png(*heatmap, render::error_heatmap(per_pixel, a.width, a.height), *view);

    const bool is_over = max && (metric == "psnr" ? value < *max : value > *max);
    std::printf("%s %.6g%s\n", metric.c_str(), value,
                max ? (is_over ? (metric == "psnr" ? "  below --max" : "  over --max") : "  ok") : "");
    return is_over ? 1 : 0;
}

}  // namespace mstamp::tools
