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
#include "render/texture.h"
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
    return test::write_sqrt_ocio_config(dir / "test.ocio", true);
}

Image flat(std::initializer_list<float> rgb_values) {
    Image image;
    image.width = int(rgb_values.size() / 3);
    image.height = 1;
    image.channels = {"R", "G", "B"};
    image.pixels = rgb_values;
    return image;
}

DisplayDesc desc_of(const std::string& config, const std::string& display, const std::string& view,
                    const std::string& where, const std::string& texture_space = "") {
    DisplayDesc d;
    d.config = config;
    d.display = display;
    d.view = view;
    d.where = where;
    d.texture_space = texture_space;
    return d;
}

int code(const Image& png, int x, int c) { return int(std::lround(png.at(x, 0, c) * 255)); }

TEST(OcioDisplay, PngCodesAreTheViewOfTheConfig) {
    test::ScratchDir dir;
    DisplayDesc desc = desc_of(write_config(dir), "monitor", "sqrt", "test");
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
    const std::unique_ptr<DisplayTransform> defaults =
        make_display(desc_of(desc.config, "", "", "test"));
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
    EXPECT_NE(message(desc_of(dir / "missing.ocio", "", "", "scene.json:/render/color"))
                  .find("scene.json:/render/color: " + (dir / "missing.ocio")),
              std::string::npos);
    EXPECT_NE(message(desc_of(config, "tv", "", "here")).find("no display 'tv'; displays: monitor"),
              std::string::npos);
    EXPECT_NE(message(desc_of(config, "monitor", "film", "here"))
                  .find("has no view 'film'; views: sqrt, raw"),
              std::string::npos);
    EXPECT_NE(message(desc_of("", "monitor", "", "here")).find("needs an OpenColorIO config"),
              std::string::npos);
    ::unsetenv("OCIO");
    EXPECT_NE(
        message(desc_of("$OCIO", "", "", "here")).find("the OCIO environment variable is not set"),
        std::string::npos);
    ::setenv("OCIO", config.c_str(), 1);
    EXPECT_NO_THROW(make_display(desc_of("$OCIO", "", "", "here")));
    ::unsetenv("OCIO");
}

TEST(OcioTextures, ColourTexturesDecodeFromTheConfigsTextureSpace) {
    test::ScratchDir dir;
    const std::string config = write_config(dir);
    // An 8-bit texture: codes 128 and 51 (0.2). From sqrt_encoded to linear squares them.
    Image image = flat({128 / 255.0f, 51 / 255.0f, 0.0f});
    write_png(dir / "t.png", image, *make_display(desc_of(config, "monitor", "raw", "test")));
    TextureCache ocio(make_texture_decoder(desc_of(config, "", "", "test", "sqrt_encoded")));
    const Texture* t = ocio.get(dir / "t.png", true, "test");
    EXPECT_NEAR(t->texels()[0].x, std::pow(128 / 255.0, 2), 1e-5);
    EXPECT_NEAR(t->texels()[0].y, 0.04, 1e-5);
    // A linear (data) texture is not decoded; the default cache decodes sRGB by its formula.
    EXPECT_NEAR(ocio.get(dir / "t.png", false, "test")->texels()[0].x, 128 / 255.0, 1e-6);
    TextureCache plain;
    EXPECT_NEAR(plain.get(dir / "t.png", true, "test")->texels()[0].x, srgb_to_linear(128 / 255.0f),
                1e-6);
    try {
        make_texture_decoder(desc_of(config, "", "", "scene.json:/render/color", "ACEScg"));
        ADD_FAILURE() << "an unknown colour space was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "no colour space 'ACEScg'; colour spaces: linear, sqrt_encoded"),
                  std::string::npos)
            << e.what();
    }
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
