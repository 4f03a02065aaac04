// Stamp instances: what the motion shaders produce, per frame, for the renderer.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace mstamp::stamps {

/// One motion stamp on one frame: which brush pose to draw and where. World space; the
/// transform applies scale, then orientation, then translation to the brush's model space.
struct StampInstance {
    int id = 0;            ///< stable across frames: one stamp per (layer, cluster)
    int cluster = 0;       ///< cluster id in the layer's tracks
    std::string layer;
    std::string brush;
    std::string clip;      ///< empty: the brush's rest pose
    double clip_time = 0.0;  ///< seconds into the clip
    glm::vec3 position{0.0f};
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  ///< unit quaternion (w, x, y, z)
    glm::vec3 scale{1.0f};
    float opacity = 1.0f;
    std::vector<std::pair<std::string, double>> params;  ///< sorted by name
    glm::vec3 tint{1.0f};

    bool operator==(const StampInstance&) const = default;
};

/// The stamps of one frame, ordered by layer, then by cluster.
struct StampFrame {
    int frame = 0;
    std::vector<StampInstance> stamps;

    bool operator==(const StampFrame&) const = default;
};

/// Every frame's stamps (format mstamp.stamps/1); frames ascending, only frames with stamps
/// or inside the evaluated range.
struct StampSet {
    double fps = 24.0;
    std::vector<StampFrame> frames;

    bool operator==(const StampSet&) const = default;
    /// Total number of stamp instances over all frames.
    size_t instance_count() const {
        size_t n = 0;
        for (const StampFrame& f : frames) n += f.stamps.size();
        return n;
    }
};

}  // namespace mstamp::stamps
