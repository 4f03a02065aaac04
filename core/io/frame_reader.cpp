// Extension dispatch for per-frame files.
#include "core/io/frame_reader.h"

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "core/io/obj_io.h"
#include "core/io/ply_io.h"
#include "core/io/vdb_points.h"

namespace mstamp::core {

namespace {
std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}
}  // namespace

bool is_frame_file(const std::string& path) {
    const std::string ext = lower_extension(path);
    return ext == ".ply" || ext == ".obj" || ext == ".vdb";
}

Frame read_frame_file(const std::string& path, Frame reuse) {
    const std::string ext = lower_extension(path);
    if (ext == ".ply") return read_ply(path, std::move(reuse));
    if (ext == ".obj") return read_obj(path);
    if (ext == ".vdb") return read_vdb_points(path);
    throw Error(path, "unknown file type '" + ext + "' (expected .ply, .obj or .vdb)");
}

}  // namespace mstamp::core
