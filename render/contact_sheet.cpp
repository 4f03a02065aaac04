// Contact sheets: box-filtered thumbnails of a frame sequence, tiled and labelled, as one PNG.
#include "render/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <regex>

#include "core/error.h"
#include "render/display.h"
#include "render/image_io.h"

namespace mstamp::render {

namespace {

/// A linear RGB thumbnail.
struct Thumbnail {
    int width = 0;
    int height = 0;
    std::vector<float> rgb;
};

/// One source pixel's share of an output pixel along one axis.
struct Tap {
    int index;
    float weight;
};

/// Area-weighted taps of each of `out` output pixels over `in` source pixels (a box filter:
/// output pixel i covers source [i·in/out, (i+1)·in/out), each source pixel weighted by its
/// overlap).
std::vector<std::vector<Tap>> box_taps(int in, int out) {
    std::vector<std::vector<Tap>> taps(static_cast<size_t>(out));
    const double scale = double(in) / double(out);
    for (int i = 0; i < out; ++i) {
        const double lo = i * scale, hi = (i + 1) * scale;
        const int first = int(std::floor(lo));
        const int last = std::min(in - 1, int(std::ceil(hi)) - 1);
        for (int s = first; s <= last; ++s) {
            const double overlap = std::min(hi, double(s + 1)) - std::max(lo, double(s));
            if (overlap > 0) taps[size_t(i)].push_back({s, float(overlap / scale)});
        }
    }
    return taps;
}

Thumbnail make_thumbnail(const std::string& path, int thumb_width) {
    const Image image = read_image(path);
    const int r = image.channel("R"), g = image.channel("G"), b = image.channel("B");
    if (r < 0 || g < 0 || b < 0) throw Error(path, "a contact sheet needs R, G and B channels");
    Thumbnail t;
    t.width = thumb_width;
    t.height = std::max(1, int(std::lround(double(image.height) * thumb_width / image.width)));
    const auto xt = box_taps(image.width, t.width);
    const auto yt = box_taps(image.height, t.height);
    t.rgb.assign(size_t(t.width) * size_t(t.height) * 3, 0.0f);
    const int src[3] = {r, g, b};
    for (int oy = 0; oy < t.height; ++oy)
        for (int ox = 0; ox < t.width; ++ox) {
            float* out = &t.rgb[(size_t(oy) * size_t(t.width) + size_t(ox)) * 3];
            for (const Tap& ty : yt[size_t(oy)])
                for (const Tap& tx : xt[size_t(ox)])
                    for (int c = 0; c < 3; ++c) {
                        const float v = image.at(tx.index, ty.index, src[c]);
                        if (std::isfinite(v)) out[c] += ty.weight * tx.weight * v;
                    }
        }
    return t;
}

/// 3×5 glyphs, rows top to bottom, bit 2 the left column: digits 0–9, then '-'.
constexpr unsigned char kGlyphs[11][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
    {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
    {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}, {0, 0, 7, 0, 0},
};

/// Draws `number` at the bottom left of the cell whose thumbnail starts at (x0, y0): a black box
/// of s·(4n+1) × 7s pixels holding n white glyphs of 3s × 5s, s apart, s from the box's edges.
void draw_label(Image& sheet, int x0, int y0, int thumb_w, int thumb_h, int number, int s) {
    const std::string text = std::to_string(number);
    const int n = int(text.size());
    const int box_w = s * (4 * n + 1), box_h = 7 * s;
    const int by = y0 + thumb_h - box_h;
    auto put = [&](int x, int y, float v) {
        if (x < x0 || x >= x0 + thumb_w || y < y0 || y >= y0 + thumb_h) return;
        float* px = &sheet.pixels[(size_t(y) * size_t(sheet.width) + size_t(x)) * 3];
        px[0] = px[1] = px[2] = v;
    };
    for (int y = 0; y < box_h; ++y)
        for (int x = 0; x < box_w; ++x) put(x0 + x, by + y, 0.0f);
    for (int i = 0; i < n; ++i) {
        const int glyph = text[size_t(i)] == '-' ? 10 : text[size_t(i)] - '0';
        for (int row = 0; row < 5; ++row)
            for (int col = 0; col < 3; ++col) {
                if (!(kGlyphs[glyph][row] & (4 >> col))) continue;
                for (int dy = 0; dy < s; ++dy)
                    for (int dx = 0; dx < s; ++dx)
                        put(x0 + s + i * 4 * s + col * s + dx, by + s + row * s + dy, 1.0f);
            }
    }
}

/// The sheet after its view: values are display code values already.
class DisplayEncoded final : public DisplayTransform {
  public:
    void apply(float*, size_t) const override {}
    std::string name() const override { return "display-encoded"; }
};

}  // namespace

void write_contact_sheet(const std::vector<std::string>& exr_paths,
                         const std::vector<int>& frame_numbers, const std::string& png_path,
                         const ContactSheetOptions& options) {
    if (exr_paths.empty()) throw Error(png_path, "a contact sheet needs at least one frame");
    if (exr_paths.size() != frame_numbers.size())
        throw Error(png_path, "contact sheet given " + std::to_string(exr_paths.size()) +
                                  " frames but " + std::to_string(frame_numbers.size()) +
                                  " frame numbers");
    if (options.thumb_width < 1)
        throw Error(png_path, "contact sheet thumbnail width must be >= 1");
    if (options.columns < 0 || options.spacing < 0)
        throw Error(png_path, "contact sheet columns and spacing must be >= 0");

    std::vector<Thumbnail> thumbs;
    thumbs.reserve(exr_paths.size());
    int cell_h = 0;
    for (const std::string& path : exr_paths) {
        thumbs.push_back(make_thumbnail(path, options.thumb_width));
        cell_h = std::max(cell_h, thumbs.back().height);
    }
    const int n = int(thumbs.size());
    const int cell_w = options.thumb_width;
    int columns = options.columns;
    if (columns == 0)  // about square: columns·cell_w ≈ rows·cell_h with rows = n / columns
        columns = int(std::lround(std::sqrt(double(n) * cell_h / cell_w)));
    columns = std::clamp(columns, 1, n);
    const int rows = (n + columns - 1) / columns;

    const int sp = options.spacing;
    Image sheet;
    sheet.width = sp + columns * (cell_w + sp);
    sheet.height = sp + rows * (cell_h + sp);
    sheet.channels = {"R", "G", "B"};
    sheet.pixels.assign(size_t(sheet.width) * size_t(sheet.height) * 3, 0.0f);
    for (int i = 0; i < n; ++i) {
        const Thumbnail& t = thumbs[size_t(i)];
        const int x0 = sp + (i % columns) * (cell_w + sp);
        const int y0 = sp + (i / columns) * (cell_h + sp);
        for (int y = 0; y < t.height; ++y)
            std::copy_n(&t.rgb[size_t(y) * size_t(t.width) * 3], size_t(t.width) * 3,
                        &sheet.pixels[(size_t(y0 + y) * size_t(sheet.width) + size_t(x0)) * 3]);
    }
    // Through the view, then the labels in display values (black boxes, white digits).
    const std::unique_ptr<DisplayTransform> builtin = options.display ? nullptr : builtin_display();
    (options.display ? *options.display : *builtin)
        .apply(sheet.pixels.data(), sheet.pixels.size() / 3);
    const int label_scale = std::max(1, cell_w / 96);
    if (options.label_frames)
        for (int i = 0; i < n; ++i) {
            const Thumbnail& t = thumbs[size_t(i)];
            draw_label(sheet, sp + (i % columns) * (cell_w + sp),
                       sp + (i / columns) * (cell_h + sp), t.width, t.height,
                       frame_numbers[size_t(i)], label_scale);
        }
    write_png(png_path, sheet, DisplayEncoded{});
}

std::string contact_sheet_path(const std::string& output_pattern) {
    const std::filesystem::path pattern(output_pattern);
    std::string name = pattern.filename().string();
    const std::string ext = pattern.extension().string();
    if (!ext.empty()) name.resize(name.size() - ext.size());
    static const std::regex field("[._-]?(#+|%0?[0-9]*d)");
    name = std::regex_replace(name, field, "", std::regex_constants::format_first_only);
    const std::string file = name.empty() ? "contact.png" : name + ".contact.png";
    return (pattern.parent_path() / file).string();
}

}  // namespace mstamp::render
