// Helpers shared by the simulator tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <string>

#include "core/frame.h"

namespace mstamp::test {

/// The shipped simulation configs.
inline const std::string kSims = std::string(MSTAMP_SOURCE_DIR) + "/scenes/sims/";

/// Every triangle edge's length now divided by its length in `rest`, worst deviation from 1.
inline double worst_edge_strain(const core::Frame& rest, const core::Frame& now) {
    double worst = 0.0;
    for (const glm::uvec3& t : rest.triangles)
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = t[k], b = t[(k + 1) % 3];
            const double l0 = glm::length(rest.positions[a] - rest.positions[b]);
            const double l1 = glm::length(now.positions[a] - now.positions[b]);
            worst = std::max(worst, std::abs(l1 / l0 - 1.0));
        }
    return worst;
}

}  // namespace mstamp::test
