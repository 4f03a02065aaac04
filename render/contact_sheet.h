// A contact sheet: every frame of a shot as a small thumbnail in one sRGB PNG, for a glance.
#pragma once

#include <string>
#include <vector>

namespace mstamp::render {

class DisplayTransform;

/// How a contact sheet is laid out.
struct ContactSheetOptions {
    int thumb_width = 192;  ///< thumbnail width in pixels; the height keeps the frame's aspect
    int columns = 0;  ///< thumbnails per row; 0 picks a count that makes the sheet about square
    int spacing = 2;  ///< pixels between thumbnails and around the sheet (background black)
    bool label_frames =
        true;  ///< stamp each frame number in small digits at the thumbnail's bottom left
    /// The view the thumbnails go through (not owned); nullptr: the built-in view.
    const DisplayTransform* display = nullptr;
};

/// Reads the frames (any image render::read_image reads; the beauty R, G, B channels are used),
/// box-filters each down to `thumb_width` pixels wide, tiles them left to right and top to bottom
/// in `frame_numbers`' order, optionally labels each with its number (white 3×5 digits on a black
/// box, scaled 1× per 96 pixels of thumbnail width), and writes an 8-bit PNG through
/// `options.display` (write_png) to a temporary beside `png_path` renamed into place.
/// Non-finite pixel values count as 0. Errors (a frame that cannot be read or has no RGB,
/// mismatched list sizes, an empty list) are mstamp::Error naming the file.
void write_contact_sheet(const std::vector<std::string>& exr_paths,
                         const std::vector<int>& frame_numbers, const std::string& png_path,
                         const ContactSheetOptions& options = {});

/// The contact sheet path of a frame output pattern: `out/shot.####.exr` → `out/shot.contact.png`
/// (the file name without its frame field, the separator before it and the extension).
std::string contact_sheet_path(const std::string& output_pattern);

}  // namespace mstamp::render
