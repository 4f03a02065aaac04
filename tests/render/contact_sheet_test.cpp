// Contact sheets: thumbnails are box-filtered linear RGB through the built-in view (or a given
// one), tiled in order, labelled.
#include "render/contact_sheet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "render/image_io.h"
#include "tests/test_util.h"

namespace mstamp::render {
namespace {

/// An RGB EXR whose pixel (x, y) is `fn(x, y)`; values chosen exactly representable in half.
template <typename Fn>
std::string write_frame(const test::ScratchDir& dir, const std::string& name, int w, int h, Fn fn) {
    Image image;
    image.width = w;
    image.height = h;
    image.channels = {"R", "G", "B", "A", "stamp_id"};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const auto [r, g, b] = fn(x, y);
            image.pixels.insert(image.pixels.end(), {r, g, b, 1.0f, 42.0f});
        }
    const std::string path = dir / name;
    write_exr(path, image);
    return path;
}

/// The 8-bit code the built-in view gives a linear value, from its definition (render/display.h):
/// the sRGB curve (IEC 61966-2-1) of x up to 0.6, of 0.6 + 0.4·(x − 0.6)/((x − 0.6) + 0.4) above.
int srgb8(double linear) {
    linear = std::max(linear, 0.0);
    if (linear > 0.6) linear = 0.6 + 0.4 * (linear - 0.6) / ((linear - 0.6) + 0.4);
    const double e =
        linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
    return int(std::lround(e * 255));
}

/// The 8-bit code of channel c of sheet pixel (x, y).
int code(const Image& sheet, int x, int y, int c) {
    return int(std::lround(sheet.at(x, y, c) * 255));
}

struct Rgb {
    float r, g, b;
};

TEST(ContactSheet, ThumbnailIsTheBoxFilteredFrameInSrgb) {
    test::ScratchDir dir;
    // 8×4 gradient: R = x/8, G = y/4, B = 0.5. Halved to 4×2, each output pixel averages a 2×2
    // block.
    const std::string f = write_frame(dir, "a.0001.exr", 8, 4, [](int x, int y) {
        return Rgb{float(x) / 8, float(y) / 4, 0.5f};
    });
    ContactSheetOptions options;
    options.thumb_width = 4;
    options.spacing = 1;
    options.label_frames = false;
    write_contact_sheet({f}, {1}, dir / "sheet.png", options);
    const Image sheet = read_image(dir / "sheet.png");
    ASSERT_EQ(sheet.width, 1 + 4 + 1);
    ASSERT_EQ(sheet.height, 1 + 2 + 1);
    ASSERT_EQ(sheet.channel_count(), 3);
    for (int oy = 0; oy < 2; ++oy)
        for (int ox = 0; ox < 4; ++ox) {
            const double r = (2 * ox + 0.5) / 8, g = (2 * oy + 0.5) / 4;
            EXPECT_EQ(code(sheet, 1 + ox, 1 + oy, 0), srgb8(r)) << ox << "," << oy;
            EXPECT_EQ(code(sheet, 1 + ox, 1 + oy, 1), srgb8(g)) << ox << "," << oy;
            EXPECT_EQ(code(sheet, 1 + ox, 1 + oy, 2), srgb8(0.5)) << ox << "," << oy;
        }
    // The spacing border is black.
    for (int x = 0; x < sheet.width; ++x) EXPECT_EQ(code(sheet, x, 0, 0), 0);
    EXPECT_EQ(code(sheet, 5, 2, 1), 0);
}

TEST(ContactSheet, FractionalRatioWeightsPixelsByOverlap) {
    test::ScratchDir dir;
    // 3×1 → 2×1 (height rounds to 1): output 0 covers source [0, 1.5), output 1 covers [1.5, 3).
    const std::string f = write_frame(dir, "f.exr", 3, 1, [](int x, int) {
        const float v[3] = {0.0f, 0.75f, 0.25f};
        return Rgb{v[x], 1.0f, 4.0f};
    });
    ContactSheetOptions options;
    options.thumb_width = 2;
    options.spacing = 0;
    options.label_frames = false;
    write_contact_sheet({f}, {1}, dir / "s.png", options);
    const Image sheet = read_image(dir / "s.png");
    ASSERT_EQ(sheet.width, 2);
    ASSERT_EQ(sheet.height, 1);
    EXPECT_EQ(code(sheet, 0, 0, 0), srgb8((0.0 + 0.5 * 0.75) / 1.5));
    EXPECT_EQ(code(sheet, 1, 0, 0), srgb8((0.5 * 0.75 + 0.25) / 1.5));
    EXPECT_EQ(code(sheet, 0, 0, 1), srgb8(1.0));  // 231: display white is left for highlights
    EXPECT_EQ(code(sheet, 1, 0, 2), srgb8(4.0));  // over-range values roll off below white
    EXPECT_LT(code(sheet, 0, 0, 1), code(sheet, 1, 0, 2));
    EXPECT_LT(code(sheet, 1, 0, 2), 255);
}

TEST(ContactSheet, FramesTileInOrderAndAreLabelled) {
    test::ScratchDir dir;
    // Three flat frames of 192×96 → 96×48 thumbnails; two columns, so the fourth cell stays black.
    const float level[3] = {0.25f, 0.5f, 0.75f};
    std::vector<std::string> paths;
    for (int i = 0; i < 3; ++i)
        paths.push_back(
            write_frame(dir, "shot." + std::to_string(7 + i) + ".exr", 192, 96, [&](int, int) {
                return Rgb{level[i], level[i], level[i]};
            }));
    ContactSheetOptions options;
    options.thumb_width = 96;
    options.columns = 2;
    options.spacing = 2;
    write_contact_sheet(paths, {7, 8, 10}, dir / "sheet.png", options);
    const Image sheet = read_image(dir / "sheet.png");
    ASSERT_EQ(sheet.width, 2 + 2 * (96 + 2));
    ASSERT_EQ(sheet.height, 2 + 2 * (48 + 2));
    const int cell_x[4] = {2, 100, 2, 100}, cell_y[4] = {2, 2, 52, 52};
    for (int i = 0; i < 3; ++i)  // top right of each thumbnail, away from its label
        EXPECT_EQ(code(sheet, cell_x[i] + 90, cell_y[i] + 5, 0), srgb8(level[i])) << "cell " << i;
    EXPECT_EQ(code(sheet, cell_x[3] + 50, cell_y[3] + 20, 0), 0);

    // Label of frame 7 (scale 1 at 96 px): a 5×7 black box at the thumbnail's bottom left,
    // the glyph "7" = rows 111,001,001,001,001 starting one pixel in.
    const int bx = cell_x[0], by = cell_y[0] + 48 - 7;
    for (int x = 0; x < 5; ++x) EXPECT_EQ(code(sheet, bx + x, by, 0), 0) << "box top row " << x;
    for (int x = 1; x <= 3; ++x)
        EXPECT_EQ(code(sheet, bx + x, by + 1, 0), 255) << "glyph top row " << x;
    for (int row = 2; row <= 5; ++row) {
        EXPECT_EQ(code(sheet, bx + 1, by + row, 0), 0) << "row " << row;
        EXPECT_EQ(code(sheet, bx + 3, by + row, 0), 255) << "row " << row;
    }
    EXPECT_EQ(code(sheet, bx + 5, by + 1, 0), srgb8(level[0]));  // right of the box: the image
    // Frame 10 has two glyphs: "1" = 010,110,010,010,111 then "0" = 111,101,101,101,111, 4 px
    // apart.
    const int cx = cell_x[2], cy = cell_y[2] + 48 - 7;
    EXPECT_EQ(code(sheet, cx + 2, cy + 1, 0), 255);  // "1" top middle
    EXPECT_EQ(code(sheet, cx + 1, cy + 1, 0), 0);
    EXPECT_EQ(code(sheet, cx + 1, cy + 2, 0), 255);
    EXPECT_EQ(code(sheet, cx + 5, cy + 3, 0), 255);  // "0" left column
    EXPECT_EQ(code(sheet, cx + 6, cy + 3, 0), 0);    // "0" hollow middle
    EXPECT_EQ(code(sheet, cx + 8, cy + 0, 0), 0);    // box covers s·(4·2+1) = 9 px
    EXPECT_EQ(code(sheet, cx + 9, cy + 0, 0), srgb8(level[2]));
}

TEST(ContactSheet, DefaultColumnsMakeAnAboutSquareSheet) {
    test::ScratchDir dir;
    std::vector<std::string> paths;
    std::vector<int> numbers;
    for (int i = 0; i < 6; ++i) {
        paths.push_back(write_frame(dir, "f" + std::to_string(i) + ".exr", 64, 36, [](int, int) {
            return Rgb{0.5f, 0.5f, 0.5f};
        }));
        numbers.push_back(i + 1);
    }
    ContactSheetOptions options;
    options.thumb_width = 32;  // cells 32×18: two columns × three rows is 70×62
    write_contact_sheet(paths, numbers, dir / "sheet.png", options);
    const Image sheet = read_image(dir / "sheet.png");
    EXPECT_EQ(sheet.width, 2 + 2 * 34);
    EXPECT_EQ(sheet.height, 2 + 3 * 20);
}

TEST(ContactSheet, ErrorsNameTheFile) {
    test::ScratchDir dir;
    test::expect_error([&] { write_contact_sheet({dir / "missing.0001.exr"}, {1}, dir / "s.png"); },
                       {"missing.0001.exr", "no such file"});
    test::write_text(dir / "broken.exr", "not an image");
    test::expect_error([&] { write_contact_sheet({dir / "broken.exr"}, {1}, dir / "s.png"); },
                       {"broken.exr"});
    const std::string f = write_frame(dir, "ok.exr", 4, 4, [](int, int) { return Rgb{0, 0, 0}; });
    test::expect_error(
        [&] {
            write_contact_sheet({f}, {1, 2}, dir / "s.png");
        },
        {"s.png", "1 frames but 2"});
    test::expect_error([&] { write_contact_sheet({}, {}, dir / "s.png"); },
                       {"s.png", "at least one frame"});
    EXPECT_FALSE(std::filesystem::exists(dir / "s.png"));
}

TEST(ContactSheet, PathDropsTheFrameFieldAndExtension) {
    EXPECT_EQ(contact_sheet_path("out/butterfly_wave.####.exr"), "out/butterfly_wave.contact.png");
    EXPECT_EQ(contact_sheet_path("/r/shot_%04d.exr"), "/r/shot.contact.png");
    EXPECT_EQ(contact_sheet_path("beauty.#.exr"), "beauty.contact.png");
    EXPECT_EQ(contact_sheet_path("frames/####.exr"), "frames/contact.png");
}

}  // namespace
}  // namespace mstamp::render
