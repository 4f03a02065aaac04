// PointDataGrid decoding, built as the module libmstamp_vdb.so (see core/io/vdb_backend.h):
// the only place in core/ that includes OpenVDB.
#include "core/io/vdb_backend.h"

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/points/AttributeArrayString.h>
#include <openvdb/points/AttributeGroup.h>
#include <openvdb/points/PointDataGrid.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "core/error.h"

namespace mstamp::core {

namespace {

namespace vp = openvdb::points;

void initialize_openvdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

/// Reads every grid of a .vdb file.
openvdb::GridPtrVecPtr read_grids(const std::string& path) {
    initialize_openvdb();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw Error(path, "no such file");
    try {
        // Through our own stream, set to throw on a short read. Alone, OpenVDB may stop early on
        // a truncated file without a word, or trip an internal assertion on the zeros a failed
        // read leaves behind; openvdb::io::File's descriptor walk can even loop.
        std::ifstream in(path, std::ios::binary);
        if (!in) throw Error(path, "cannot open the file");
        in.exceptions(std::ios::failbit | std::ios::badbit);
        openvdb::io::Stream stream(in, /*delayLoad=*/false);
        return stream.getGrids();
    } catch (const std::ios_base::failure&) {
        throw Error(path, "the file ends inside its grid data (truncated?)");
    } catch (const openvdb::Exception& e) {
        throw Error(path, std::string("cannot read VDB file: ") + e.what());
    } catch (const std::bad_alloc&) {
        throw Error(path, "cannot read VDB file: corrupt sizes (allocation failed)");
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(path, std::string("cannot read VDB file: ") + e.what());
    }
}

/// What a point attribute becomes in the frame.
enum class Target { Skip, Position, Velocity, Normal, Id, Scalar, Vector };

/// Reads one leaf's values of a scalar attribute stored as T (any codec) into `out` from
/// `base` on, converted to Out (float for scalars, int64 for ids); false when it is not a T.
template <typename T, typename Out>
bool read_as(const vp::AttributeArray& array, std::vector<Out>& out, size_t base) {
    if (!array.hasValueType<T>()) return false;
    vp::AttributeHandle<T> handle(array);
    for (openvdb::Index i = 0; i < handle.size(); ++i) out[base + i] = Out(handle.get(i));
    return true;
}

bool read_any_scalar(const vp::AttributeArray& array, std::vector<float>& out, size_t base) {
    return read_as<float>(array, out, base) || read_as<double>(array, out, base) ||
           read_as<int32_t>(array, out, base) || read_as<int64_t>(array, out, base) ||
           read_as<int16_t>(array, out, base) || read_as<int8_t>(array, out, base) ||
           read_as<uint8_t>(array, out, base) || read_as<uint16_t>(array, out, base) ||
           read_as<uint32_t>(array, out, base) || read_as<uint64_t>(array, out, base) ||
           read_as<bool>(array, out, base);
}

bool is_integer_type(const vp::AttributeArray& a) {
    return a.hasValueType<int32_t>() || a.hasValueType<int64_t>() || a.hasValueType<int16_t>() ||
           a.hasValueType<int8_t>() || a.hasValueType<uint8_t>() || a.hasValueType<uint16_t>() ||
           a.hasValueType<uint32_t>() || a.hasValueType<uint64_t>();
}

bool is_scalar_type(const vp::AttributeArray& a) {
    return a.hasValueType<float>() || a.hasValueType<double>() || a.hasValueType<bool>() ||
           is_integer_type(a);
}

void read_any_ids(const vp::AttributeArray& array, std::vector<int64_t>& out, size_t base) {
    (void)(read_as<int64_t>(array, out, base) || read_as<int32_t>(array, out, base) ||
           read_as<int16_t>(array, out, base) || read_as<int8_t>(array, out, base) ||
           read_as<uint64_t>(array, out, base) || read_as<uint32_t>(array, out, base) ||
           read_as<uint16_t>(array, out, base) || read_as<uint8_t>(array, out, base));
}

bool is_vector_type(const vp::AttributeArray& a) {
    return a.hasValueType<openvdb::Vec3f>() || a.hasValueType<openvdb::Vec3d>() ||
           a.hasValueType<openvdb::Vec3i>();
}

template <typename V>
bool read_vector(const vp::AttributeArray& array, std::vector<glm::vec3>& out, size_t base) {
    if (!array.hasValueType<V>()) return false;
    vp::AttributeHandle<V> handle(array);
    for (openvdb::Index i = 0; i < handle.size(); ++i) {
        const V v = handle.get(i);
        out[base + i] = glm::vec3(float(v[0]), float(v[1]), float(v[2]));
    }
    return true;
}

void read_any_vector(const vp::AttributeArray& array, std::vector<glm::vec3>& out, size_t base) {
    if (!read_vector<openvdb::Vec3f>(array, out, base) &&
        !read_vector<openvdb::Vec3d>(array, out, base))
        read_vector<openvdb::Vec3i>(array, out, base);
}

std::string coord_text(const openvdb::Coord& c) {
    return "(" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " +
           std::to_string(c.z()) + ")";
}

struct Channel {
    std::string name;
    size_t index = 0;  // position in the attribute set
    Target target = Target::Skip;
    std::vector<float> scalars;      // Scalar
    std::vector<glm::vec3> vectors;  // Position, Velocity, Normal, Vector
};

Frame decode_points(const vp::PointDataGrid& grid, const std::string& where) {
    Frame frame;
    const vp::PointDataTree& tree = grid.constTree();
    auto first_leaf = tree.cbeginLeaf();
    if (!first_leaf) return frame;  // a points grid with no points

    const vp::AttributeSet::Descriptor& descriptor = first_leaf->attributeSet().descriptor();
    std::vector<Channel> channels;
    for (const auto& [name, index] : descriptor.map()) {
        const vp::AttributeArray& array = first_leaf->constAttributeArray(index);
        Channel c;
        c.name = name;
        c.index = index;
        if (vp::isGroup(array) || vp::isString(array) || array.stride() != 1) continue;
        const bool is_vector = is_vector_type(array);
        const bool is_scalar = is_scalar_type(array);
        if (name == "P") {
            if (!is_vector) throw Error(where, "points attribute 'P' is not a 3-vector");
            c.target = Target::Position;
        } else if (name == "v" && is_vector) {
            c.target = Target::Velocity;
        } else if (name == "N" && is_vector) {
            c.target = Target::Normal;
        } else if (name == "id" && is_integer_type(array)) {
            c.target = Target::Id;
        } else if (is_scalar) {
            c.target = Target::Scalar;
        } else if (is_vector) {
            c.target = Target::Vector;
        } else {
            continue;
        }
        channels.push_back(std::move(c));
    }
    // The attribute set's own order, so attributes list as the writer made them.
    std::sort(channels.begin(), channels.end(),
              [](const Channel& a, const Channel& b) { return a.index < b.index; });
    const auto has_position = std::any_of(channels.begin(), channels.end(), [](const Channel& c) {
        return c.target == Target::Position;
    });
    if (!has_position)
        throw Error(where, "points grid '" + grid.getName() + "' has no 'P' attribute");

    size_t total = 0;
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) total += leaf->pointCount();
    for (Channel& c : channels) {
        if (c.target == Target::Scalar)
            c.scalars.resize(total);
        else if (c.target == Target::Id)
            frame.ids.resize(total);
        else
            c.vectors.resize(total);
    }

    const openvdb::math::Transform& xform = grid.transform();
    size_t base = 0;
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) {
        if (!(leaf->attributeSet().descriptor() == descriptor))
            throw Error(
                where, "points grid '" + grid.getName() + "' has leaves with different attributes");
        const size_t count = leaf->pointCount();
        for (Channel& c : channels) {
            const vp::AttributeArray& array = leaf->constAttributeArray(c.index);
            // Sizes come from the file: check them before writing through them.
            if (array.size() != count)
                throw Error(where, "corrupt points leaf at " + coord_text(leaf->origin()) +
                                       ": attribute '" + c.name + "' has " +
                                       std::to_string(array.size()) + " values for " +
                                       std::to_string(count) + " points");
            if (c.target == Target::Position) {
                // Positions are voxel-local offsets: add the voxel, then go to world space.
                read_any_vector(array, c.vectors, base);
                for (auto it = leaf->beginIndexAll(); it; ++it) {
                    if (*it >= count)
                        throw Error(where, "corrupt points leaf at " + coord_text(leaf->origin()) +
                                               ": point index past its point count");
                    glm::vec3& p = c.vectors[base + *it];
                    const openvdb::Vec3d index_space =
                        it.getCoord().asVec3d() + openvdb::Vec3d(p.x, p.y, p.z);
                    const openvdb::Vec3d world = xform.indexToWorld(index_space);
                    p = glm::vec3(float(world[0]), float(world[1]), float(world[2]));
                }
            } else if (c.target == Target::Scalar) {
                read_any_scalar(array, c.scalars, base);
            } else if (c.target == Target::Id) {
                // Ids stay exact: read as 64-bit integers, never through float.
                read_any_ids(array, frame.ids, base);
            } else {
                read_any_vector(array, c.vectors, base);
            }
        }
        base += count;
    }

    for (Channel& c : channels) {
        switch (c.target) {
            case Target::Position:
                frame.positions = std::move(c.vectors);
                break;
            case Target::Velocity:
                frame.velocities = std::move(c.vectors);
                break;
            case Target::Normal:
                frame.normals = std::move(c.vectors);
                break;
            case Target::Scalar:
                frame.attributes.push_back({c.name, std::move(c.scalars)});
                break;
            case Target::Vector: {
                const char* suffix[3] = {".x", ".y", ".z"};
                for (int k = 0; k < 3; ++k) {
                    std::vector<float> values(total);
                    for (size_t i = 0; i < total; ++i) values[i] = c.vectors[i][k];
                    frame.attributes.push_back({c.name + suffix[k], std::move(values)});
                }
                break;
            }
            case Target::Id:
            case Target::Skip:
                break;
        }
    }
    return frame;
}

std::string grid_list(const openvdb::GridPtrVec& grids) {
    std::string list;
    for (const openvdb::GridBase::Ptr& g : grids)
        list += (list.empty() ? "" : ", ") +
                (g->getName().empty() ? std::string("(unnamed)") : g->getName()) + " (" +
                g->valueType() + ")";
    return list.empty() ? "no grids" : "grids: " + list;
}

Frame read_points(const std::string& path) {
    const openvdb::GridPtrVecPtr grids = read_grids(path);
    for (const openvdb::GridBase::Ptr& g : *grids) {
        if (const auto points = openvdb::gridConstPtrCast<vp::PointDataGrid>(g)) {
            Frame frame;
            try {
                frame = decode_points(*points, path);
            } catch (const openvdb::Exception& e) {
                throw Error(path, std::string("cannot decode points grid: ") + e.what());
            }
            frame.validate(path);
            return frame;
        }
    }
    throw Error(path, "no PointDataGrid in the file (" + grid_list(*grids) + ")");
}

std::vector<VdbGridSummary> list_grids(const std::string& path) {
    const openvdb::GridPtrVecPtr grids = read_grids(path);
    std::vector<VdbGridSummary> out;
    for (const openvdb::GridBase::Ptr& g : *grids)
        out.push_back({g->getName(), g->valueType(), g->isType<vp::PointDataGrid>()});
    return out;
}

const VdbBackend kBackend{&read_points, &list_grids};

}  // namespace
}  // namespace mstamp::core

extern "C" const mstamp::core::VdbBackend* mstamp_vdb_backend() { return &mstamp::core::kBackend; }
