// What the motion-shader runtime needs to know about brushes: radius, axes and clip lengths.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "stamps/brush.h"

namespace mstamp::stamps {

/// The facts about a brush that shaders read: rest-pose bounding radius, the brush's own
/// forward and up axes (in its model space), and its clips.
struct BrushInfo {
    std::string name;
    double radius = 1.0;                   ///< rest-pose bounding radius, brush units
    glm::vec3 forward{0.0f, 0.0f, 1.0f};   ///< model-space forward (glTF: +Z)
    glm::vec3 up{0.0f, 1.0f, 0.0f};        ///< model-space up (glTF: +Y)
    std::vector<ClipInfo> clips;
    /// The names stamp.params takes (Brush::params()); unset: not checked (a catalog made by
    /// hand, as in tests).
    std::optional<std::vector<std::string>> param_names{};
    std::vector<std::string> morph_targets{};  ///< by index; "" for an unnamed target

    /// The clip with this name, or nullptr.
    const ClipInfo* clip(std::string_view clip_name) const;
};

/// Brush lookup by name for the shader runtime. Implementations must be safe to call from
/// several threads at once (lookups only) and outlive every shader run that uses them.
class BrushCatalog {
public:
    virtual ~BrushCatalog() = default;
    /// The brush with this name, or nullptr when there is none.
    virtual const BrushInfo* find(std::string_view name) const = 0;
    /// Every brush name, sorted, for error messages.
    virtual std::vector<std::string> names() const = 0;
};

/// A catalog held in memory: filled from loaded brushes, or by hand in tests.
class InMemoryBrushCatalog : public BrushCatalog {
public:
    /// Adds or replaces a brush; throws mstamp::Error when its radius is not > 0, an axis is
    /// zero or forward and up are parallel, or a clip duration is negative.
    void add(BrushInfo brush);

    const BrushInfo* find(std::string_view name) const override;
    std::vector<std::string> names() const override;

private:
    std::map<std::string, BrushInfo, std::less<>> m_brushes;
};

/// Number of scene frames a clip lasts at `fps`: ceil(duration * fps), at least 1 for a
/// non-empty clip (so that `tail = clip_frames(...)` evaluates the whole clip).
int clip_frame_count(const ClipInfo& clip, double fps);

/// What shaders know of a loaded brush, under the name a scene gives it.
BrushInfo brush_info(const Brush& brush, const std::string& name);

}  // namespace mstamp::stamps
