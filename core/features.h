// Per-point features of one frame: named float columns that selection rules and clustering read.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/frame.h"

namespace mstamp::core {

/// Feature columns of one frame, one value per point. Standard names: `P.x P.y P.z`,
/// `V.x V.y V.z`, `speed`, `N.x N.y N.z`, `frame`, `time`, `age`, `curvature` (meshes), and
/// every attribute of the frame under its own name.
struct FeatureTable {
    int frame = 0;
    double time_seconds = 0.0;
    size_t point_count = 0;
    std::vector<Attribute> columns;

    const Attribute* find(std::string_view name) const {
        for (const Attribute& c : columns)
            if (c.name == name) return &c;
        return nullptr;
    }
};

}  // namespace mstamp::core
