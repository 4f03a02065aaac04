// One frame of an animation: points with optional per-point channels and optional triangles.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace mstamp::core {

/// A named float channel with one value per point.
struct Attribute {
    std::string name;
    std::vector<float> values;
};

/// A frame of points (particles or mesh vertices). Optional channels are empty when absent;
/// when present they hold exactly one entry per point. Triangles index into the points.
struct Frame {
    int frame = 0;                        ///< frame number
    std::vector<glm::vec3> positions;     ///< scene units
    std::vector<glm::vec3> velocities;    ///< scene units per second
    std::vector<int64_t> ids;             ///< stable particle ids
    std::vector<glm::vec3> normals;       ///< unit vertex normals
    std::vector<Attribute> attributes;    ///< every other per-point property
    std::vector<glm::uvec3> triangles;    ///< mesh topology (empty for particles)

    size_t size() const { return positions.size(); }
    bool has_velocities() const { return !velocities.empty(); }
    bool has_ids() const { return !ids.empty(); }
    bool has_normals() const { return !normals.empty(); }
    bool is_mesh() const { return !triangles.empty(); }

    /// The attribute with this name, or nullptr.
    const Attribute* attribute(std::string_view name) const;
    Attribute* attribute(std::string_view name);
    /// Adds (or replaces) an attribute; `values` must hold one entry per point.
    void set_attribute(std::string name, std::vector<float> values);

    /// Throws mstamp::Error naming `where` when a channel's length differs from the point
    /// count, a triangle index is out of range, or a position is NaN/Inf.
    void validate(const std::string& where) const;
};

/// Axis-aligned bounds of a set of points.
struct Bounds {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};
    bool is_empty = true;
    void extend(const glm::vec3& p);
};

Bounds bounds_of(const std::vector<glm::vec3>& points);

}  // namespace mstamp::core
