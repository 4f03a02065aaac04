// Writing small OpenVDB files for tests, the way Houdini lays out point attributes.
#pragma once

#include <openvdb/openvdb.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointDataGrid.h>
#include <openvdb/points/PointGroup.h>
#include <openvdb/tools/PointIndexGrid.h>

#include <string>
#include <vector>

namespace mstamp::test {

/// Points to write: positions (world), and optional Houdini-style attributes.
struct VdbPoints {
    std::vector<openvdb::Vec3f> P;
    std::vector<int32_t> id;            ///< "id" (int32, as Houdini writes it), if not empty
    std::vector<int64_t> id64;          ///< "id" as int64, if not empty
    std::vector<openvdb::Vec3f> v;      ///< "v", truncated to half floats, if not empty
    std::vector<float> age;             ///< "age", plain float, if not empty
    std::vector<float> pscale;          ///< "pscale", truncated to half, if not empty
    std::vector<openvdb::Vec3f> Cd;     ///< "Cd", plain vec3, if not empty
    std::vector<openvdb::Vec3f> N;      ///< "N", unit vectors (UnitVecCodec), if not empty
    std::vector<int32_t> splash_group;  ///< membership of group "splash", if not empty
    double voxel_size = 0.25;
};

/// A PointDataGrid named "points": P with 16-bit fixed-point codec, as Houdini's default.
inline openvdb::points::PointDataGrid::Ptr make_point_grid(const VdbPoints& in) {
    namespace vp = openvdb::points;
    openvdb::initialize();
    const auto xform = openvdb::math::Transform::createLinearTransform(in.voxel_size);
    const vp::PointAttributeVector<openvdb::Vec3f> positions(in.P);
    const auto index =
        openvdb::tools::createPointIndexGrid<openvdb::tools::PointIndexGrid>(positions, *xform);
    auto grid = vp::createPointDataGrid<vp::FixedPointCodec<false>, vp::PointDataGrid>(
        *index, positions, *xform);
    auto& tree = grid->tree();
    const auto& itree = index->tree();
    if (!in.id.empty()) {
        vp::appendAttribute<int32_t>(tree, "id");
        vp::populateAttribute(tree, itree, "id", vp::PointAttributeVector<int32_t>(in.id));
    }
    if (!in.id64.empty()) {
        vp::appendAttribute<int64_t>(tree, "id");
        vp::populateAttribute(tree, itree, "id", vp::PointAttributeVector<int64_t>(in.id64));
    }
    if (!in.v.empty()) {
        vp::appendAttribute<openvdb::Vec3f, vp::TruncateCodec>(tree, "v");
        vp::populateAttribute(tree, itree, "v", vp::PointAttributeVector<openvdb::Vec3f>(in.v));
    }
    if (!in.age.empty()) {
        vp::appendAttribute<float>(tree, "age");
        vp::populateAttribute(tree, itree, "age", vp::PointAttributeVector<float>(in.age));
    }
    if (!in.pscale.empty()) {
        vp::appendAttribute<float, vp::TruncateCodec>(tree, "pscale");
        vp::populateAttribute(tree, itree, "pscale", vp::PointAttributeVector<float>(in.pscale));
    }
    if (!in.Cd.empty()) {
        vp::appendAttribute<openvdb::Vec3f>(tree, "Cd");
        vp::populateAttribute(tree, itree, "Cd", vp::PointAttributeVector<openvdb::Vec3f>(in.Cd));
    }
    if (!in.N.empty()) {
        vp::appendAttribute<openvdb::Vec3f, vp::UnitVecCodec>(tree, "N");
        vp::populateAttribute(tree, itree, "N", vp::PointAttributeVector<openvdb::Vec3f>(in.N));
    }
    if (!in.splash_group.empty()) {
        vp::appendGroup(tree, "splash");
        std::vector<short> membership(in.splash_group.begin(), in.splash_group.end());
        vp::setGroup(tree, itree, membership, "splash");
    }
    grid->setName("points");
    return grid;
}

inline void write_vdb(const std::string& path, const openvdb::GridPtrVec& grids) {
    openvdb::io::File file(path);
    file.write(grids);
    file.close();
}

inline void write_point_vdb(const std::string& path, const VdbPoints& in) {
    write_vdb(path, {make_point_grid(in)});
}

/// A .vdb holding only a small float grid named "density" (no points).
inline void write_density_vdb(const std::string& path) {
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->tree().setValue(openvdb::Coord(1, 2, 3), 1.0f);
    grid->setName("density");
    write_vdb(path, {grid});
}

}  // namespace mstamp::test
