// The flowing synthetic "river" the clustering and reader benchmarks share, at the paper's
// Table 1 sizes.
//
// A river slab flows along x with a travelling wobble in y and z; points leaving the far end
// vanish and as many appear at the near end, so clusters are born and die all along. Point i of
// every frame is the same particle (its id), so frames can be written as a sequence.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/features.h"
#include "core/frame.h"
#include "tests/hash01.h"

namespace mstamp::bench {

struct River {
    size_t points;
    int frames;
    double length, width, depth;  // slab size, scene units
    double radius;                // cluster radius giving about the paper's cluster count
    double flow_per_frame;        // x advance per frame

    static double unit(uint64_t a, uint64_t b) { return test::hash01(a, b); }

    /// Frame f: every point's position and velocity (units/s at `fps`).
    void frame(int f, double fps, core::Frame& out, core::FeatureTable& features) const {
        out.frame = f;
        out.positions.resize(points);
        out.velocities.resize(points);
        features.frame = f;
        features.point_count = points;
        features.columns.resize(1);
        features.columns[0].name = "speed";
        features.columns[0].values.resize(points);
        const double k = 2.0 * M_PI / (length / 3.0), w = 0.08, amp = 0.3 * width / 6.0;
        for (size_t i = 0; i < points; ++i) {
            const double x0 = unit(i, 0) * length, y0 = unit(i, 1) * width, z0 = unit(i, 2) * depth;
            // Faster in the middle of the river than at its banks.
            const double u = flow_per_frame * (0.6 + 0.8 * std::sin(M_PI * y0 / width));
            const double x = std::fmod(x0 + u * f, length);
            const double phase = k * x + w * f;
            const double y = y0 + amp * std::sin(phase);
            const double z = z0 + 0.5 * amp * std::cos(0.7 * phase + y0);
            const double vx = u, vy = amp * std::cos(phase) * (k * u + w),
                         vz = -0.5 * amp * std::sin(0.7 * phase + y0) * 0.7 * (k * u + w);
            out.positions[i] = glm::vec3(float(x), float(y), float(z));
            out.velocities[i] = glm::vec3(float(vx * fps), float(vy * fps), float(vz * fps));
            features.columns[0].values[i] = float(std::sqrt(vx * vx + vy * vy + vz * vz) * fps);
        }
    }
};

// Table 1 "Water Fish": 134,651 points x 127 frames, 238 clusters, 6 s in the paper.
const River kWaterFish{134651, 127, 24.0, 6.0, 1.5, 1.0, 0.06};
// Table 1 "Butterfly Shirt": 457,748 points x 215 frames, 2,578 clusters, 38 s in the paper.
const River kButterflyShirt{457748, 215, 48.0, 12.0, 1.0, 0.6, 0.06};

}  // namespace mstamp::bench
