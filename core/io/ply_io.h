// PLY reading (ascii, binary little and big endian) and writing of point and mesh frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/frame.h"

namespace mstamp::core {

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

/// Reads a PLY file. Vertex properties `x y z` are required; `vx vy vz` become velocities,
/// `nx ny nz` normals, `id` ids; every other scalar property (any numeric type) is kept as a
/// float attribute. Faces (`vertex_indices` or `vertex_index` lists) are triangulated as fans.
/// Other elements are skipped. Throws mstamp::Error naming the file on any malformed input,
/// including a header that declares more data than the file holds.
/// `reuse` is a frame no longer needed whose memory the new frame takes over (its values are
/// overwritten, never read): a sequence read frame after frame then neither allocates nor
/// zeroes its channels again.
Frame read_ply(const std::string& path, Frame reuse = {});

/// Parses PLY content already in memory; `where` names it in errors; `reuse` as read_ply's.
Frame parse_ply(const std::string& bytes, const std::string& where, Frame reuse = {});

/// An extra int property written per vertex (e.g. a cluster label).
struct PlyIntChannel {
    std::string name;
    std::vector<int32_t> values;
};

struct PlyWriteOptions {
    PlyFormat format = PlyFormat::BinaryLittleEndian;
    std::vector<PlyIntChannel> int_channels;
};

/// Writes `frame` (positions, velocities, ids, normals, attributes, triangles) atomically.
void write_ply(const std::string& path, const Frame& frame, const PlyWriteOptions& options = {});

/// The PLY bytes `write_ply` would write.
std::string encode_ply(const Frame& frame, const PlyWriteOptions& options = {});

}  // namespace mstamp::core
