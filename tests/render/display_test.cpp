// Display transforms: the built-in view's curve, an OpenColorIO display/view from a config the
// test writes (a square-root view, whose 8-bit codes are known exactly), errors, and EXR
// chromaticities.
#include "render/display.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "core/error.h"
#include "render/contact_sheet.h"
#include "render/image_io.h"
#include "tests/test_util.h"

namespace mstamp::render {
namespace {

/// sRGB encoding from its definition (IEC 61966-2-1).
double srgb(double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055; }

TEST(BuiltinView, IsSrgbUpToTheKneeThenRollsOffBelowWhite) {
    for (double x : {0.0, 0.001, 0.01, 0.18, 0.5, 0.6})
        EXPECT_NEAR(builtin_view(float(x)), srgb(x), 1e-6) << x;
    // Above the knee: 0.6 + 0.4·(x − 0.6)/((x − 0.6) + 0.4), then sRGB.
    EXPECT_NEAR(builtin_view(1.0f), srgb(0.8), 1e-6);
    EXPECT_NEAR(builtin_view(4.0f), srgb(0.6 + 0.4 * 3.4 / 3.8), 1e-6);
    // Continuous with slope 1 at the knee (in linear terms): no kink in gradients.
    const float k = kBuiltinKnee, e = 1e-3f;
    EXPECT_NEAR((builtin_view(k + e) - builtin_view(k)) / (builtin_view(k) - builtin_view(k - e)),
                1.0, 0.01);
    // Increasing and never white for finite values a render gives.
    float previous = 0.0f;
    for (float x = 0.05f; x < 64.0f; x *= 1.25f) {
        EXPECT_GT(builtin_view(x), previous) << x;
        EXPECT_LT(builtin_view(x), 1.0f) << x;
        previous = builtin_view(x);
    }
    EXPECT_EQ(builtin_view(-1.0f), 0.0f);
    EXPECT_EQ(builtin_view(std::numeric_limits<float>::quiet_NaN()), 0.0f);
    EXPECT_EQ(builtin_view(std::numeric_limits<float>::infinity()), 1.0f);
}

/// A config with one display and two views: `sqrt` (display value = linear^0.5) and `raw`.
std::string write_config(const test::ScratchDir& dir) {
    const std::string path = dir / "test.ocio";
    test::write_text(path, R"(ocio_profile_version: 2
roles:
  default: linear
  scene_linear: linear
file_rules:
  - !<Rule> {name: Default, colorspace: default}
displays:
  monitor:
    - !<View> {name: sqrt, colorspace: sqrt_encoded}
    - !<View> {name: raw, colorspace: linear}
active_displays: [monitor]
active_views: [sqrt, raw]
colorspaces:
  - !<ColorSpace>
    name: linear
  - !<ColorSpace>
    name: sqrt_encoded
    from_scene_reference: !<ExponentTransform> {value: [2, 2, 2, 1], direction: inverse}
)");
    return path;
}

Image flat(std::initializer_list<float> rgb_values) {
    Image image;
    image.width = int(rgb_values.size() / 3);
    image.height = 1;
    image.channels = {"R", "G", "B"};
    image.pixels = rgb_values;
    return image;
}

int code(const Image& png, int x, int c) { return int(std::lround(png.at(x, 0, c) * 255)); }

TEST(OcioDisplay, PngCodesAreTheViewOfTheConfig) {
    test::ScratchDir dir;
    DisplayDesc desc{write_config(dir), "monitor", "sqrt", "test"};
    const std::unique_ptr<DisplayTransform> view = make_display(desc);
    write_png(dir / "a.png", flat({0.25f, 0.64f, 0.0f, 1.0f, 0.01f, 2.0f}), *view);
    const Image png = read_image(dir / "a.png");
    EXPECT_EQ(code(png, 0, 0), 128);  // √0.25 = 0.5
    EXPECT_EQ(code(png, 0, 1), 204);  // √0.64 = 0.8
    EXPECT_EQ(code(png, 0, 2), 0);
    EXPECT_EQ(code(png, 1, 0), 255);
    EXPECT_EQ(code(png, 1, 1), 26);   // √0.01 = 0.1
    EXPECT_EQ(code(png, 1, 2), 255);  // over-range clamps after the view

    // The config's defaults: the first display and its first view.
    const std::unique_ptr<DisplayTransform> defaults = make_display({desc.config, "", "", "test"});
    EXPECT_NE(defaults->name().find("monitor / sqrt"), std::string::npos) << defaults->name();
    // The contact sheet goes through the same view.
    Image frame = flat({0.25f, 0.25f, 0.25f});
    frame.channels = {"R", "G", "B"};
    write_exr(dir / "f.exr", frame);
    ContactSheetOptions options;
    options.thumb_width = 1;
    options.spacing = 0;
    options.label_frames = false;
    options.display = view.get();
    write_contact_sheet({dir / "f.exr"}, {1}, dir / "sheet.png", options);
    EXPECT_EQ(code(read_image(dir / "sheet.png"), 0, 0), 128);
}

TEST(OcioDisplay, BadConfigDisplayOrViewNameThePlace) {
    test::ScratchDir dir;
    const std::string config = write_config(dir);
    auto message = [](const DisplayDesc& d) {
        try {
            make_display(d);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message({dir / "missing.ocio", "", "", "scene.json:/render/color"})
                  .find("scene.json:/render/color: " + (dir / "missing.ocio")),
              std::string::npos);
    EXPECT_NE(message({config, "tv", "", "here"}).find("no display 'tv'; displays: monitor"),
              std::string::npos);
    EXPECT_NE(
        message({config, "monitor", "film", "here"}).find("has no view 'film'; views: sqrt, raw"),
        std::string::npos);
    EXPECT_NE(message({"", "monitor", "", "here"}).find("needs an OpenColorIO config"),
              std::string::npos);
    ::unsetenv("OCIO");
    EXPECT_NE(message({"$OCIO", "", "", "here"}).find("the OCIO environment variable is not set"),
              std::string::npos);
    ::setenv("OCIO", config.c_str(), 1);
    EXPECT_NO_THROW(make_display({"$OCIO", "", "", "here"}));
    ::unsetenv("OCIO");
}

TEST(ExrOutput, StaysLinearAndNamesItsChromaticities) {
    test::ScratchDir dir;
    write_exr(dir / "c.exr", flat({2.5f, 0.25f, 0.125f}));
    const Image back = read_image(dir / "c.exr");
    EXPECT_EQ(back.at(0, 0, 0), 2.5f);
    std::string chromaticities;
    for (const auto& [key, value] : back.metadata)
        if (key == "chromaticities") chromaticities = value;
    EXPECT_EQ(chromaticities, "0.64, 0.33, 0.3, 0.6, 0.15, 0.06, 0.3127, 0.329");
}

}  // namespace
}  // namespace mstamp::render
