// The OpenImageIO side of image I/O, built as a module of its own (libmstamp_oiio.so) and
// loaded on first use by render/image_io.cpp: OpenImageIO brings in some 260 shared
// libraries, and loading them costs every mstamp command about 0.35 s of start-up even when
// it reads or writes no image (mstamp info, cluster, stamps, report). Internal to render/.
#pragma once

#include <string>

#include "render/image_io.h"

namespace mstamp::render {

/// What the module provides. Errors are thrown as mstamp::Error naming `path`.
struct ImageBackend {
    /// Reads the file (already checked to exist and to have a sane EXR header) as float.
    Image (*read)(const std::string& path);
    /// Writes an EXR with every channel float, its metadata and chromaticities, through a
    /// temporary beside `path` renamed when complete.
    void (*write_exr)(const std::string& path, const Image& image);
    /// Writes 8-bit pixels (`channels` 3 or 4, alpha last) in the format of `path`'s extension.
    void (*write_8bit)(const std::string& path, int width, int height, int channels,
                       const unsigned char* pixels);
};

}  // namespace mstamp::render

/// The module's one entry point (looked up by name with dlsym).
extern "C" const mstamp::render::ImageBackend* mstamp_image_backend();
