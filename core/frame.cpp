// Frame channel access and validation.
#include "core/frame.h"

#include <cmath>

#include <glm/common.hpp>

#include "core/error.h"

namespace mstamp::core {

const Attribute* Frame::attribute(std::string_view name) const {
    for (const Attribute& a : attributes)
        if (a.name == name) return &a;
    return nullptr;
}

Attribute* Frame::attribute(std::string_view name) {
    for (Attribute& a : attributes)
        if (a.name == name) return &a;
    return nullptr;
}

void Frame::set_attribute(std::string name, std::vector<float> values) {
    MSTAMP_CHECK(values.size() == positions.size());
    if (Attribute* a = attribute(name)) {
        a->values = std::move(values);
        return;
    }
    attributes.push_back({std::move(name), std::move(values)});
}

void Frame::validate(const std::string& where) const {
    const size_t n = positions.size();
    auto check_len = [&](size_t len, const char* what) {
        if (len != 0 && len != n)
            throw Error(where, std::string(what) + " has " + std::to_string(len) +
                                   " entries for " + std::to_string(n) + " points");
    };
    check_len(velocities.size(), "velocity");
    check_len(ids.size(), "id");
    check_len(normals.size(), "normal");
    for (const Attribute& a : attributes)
        if (a.values.size() != n)
            throw Error(where, "attribute '" + a.name + "' has " + std::to_string(a.values.size()) +
                                   " entries for " + std::to_string(n) + " points");
    for (size_t i = 0; i < n; ++i) {
        const glm::vec3& p = positions[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error(where, "point " + std::to_string(i) + " has a non-finite position");
    }
    for (size_t t = 0; t < triangles.size(); ++t) {
        const glm::uvec3& tri = triangles[t];
        if (tri.x >= n || tri.y >= n || tri.z >= n)
            throw Error(where, "face " + std::to_string(t) + " indexes a vertex past " +
                                   std::to_string(n));
    }
}

void Bounds::extend(const glm::vec3& p) {
    if (is_empty) {
        min = max = p;
        is_empty = false;
        return;
    }
    min = glm::min(min, p);
    max = glm::max(max, p);
}

Bounds bounds_of(const std::vector<glm::vec3>& points) {
    Bounds b;
    for (const glm::vec3& p : points) b.extend(p);
    return b;
}

}  // namespace mstamp::core
