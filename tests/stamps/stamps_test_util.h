// Hand-made tracks and brushes for the stamps tests.
#pragma once

#include <cmath>
#include <functional>
#include <string>

#include <glm/geometric.hpp>

#include "core/atomic_file.h"
#include "core/tracks.h"
#include "stamps/brush_catalog.h"
#include "stamps/lua_shader.h"

namespace mstamp::test {

/// A cluster alive over [birth, death] whose centre at frame f is `center(f)`; velocities
/// are the exact derivative given by `velocity(f)` (units/s).
inline core::ClusterTrack make_track(int id, int birth, int death, float radius,
                                     const std::function<glm::vec3(int)>& center,
                                     const std::function<glm::vec3(int)>& velocity,
                                     glm::vec3 normal = glm::vec3(0, 1, 0)) {
    core::ClusterTrack t;
    t.id = id;
    t.birth = birth;
    t.death = death;
    for (int f = birth; f <= death; ++f) {
        core::ClusterSample s;
        s.frame = f;
        s.center = center(f);
        s.radius = radius;
        s.velocity = velocity(f);
        s.point_velocity = s.velocity;
        s.cluster_velocity = s.velocity;
        s.normal = normal;
        s.count = 10;
        t.samples.push_back(s);
    }
    return t;
}

inline core::Tracks make_tracks(int first, int last, double fps = 24.0) {
    core::Tracks tracks;
    tracks.fps = fps;
    tracks.first_frame = first;
    tracks.last_frame = last;
    return tracks;
}

/// The brushes the shipped shaders use, with round numbers the tests can reason about.
inline stamps::InMemoryBrushCatalog test_brushes() {
    stamps::InMemoryBrushCatalog catalog;
    catalog.add({"butterfly", 0.5, {0, 0, 1}, {0, 1, 0}, {{"spawn", 0.5}, {"idle", 1.0}, {"takeoff", 0.75}}});
    catalog.add({"fish", 0.25, {0, 0, 1}, {0, 1, 0}, {{"swim", 1.0}}});
    catalog.add({"bird", 0.4, {0, 0, 1}, {0, 1, 0}, {{"flap", 0.5}, {"glide", 2.0}}});
    catalog.add({"spring", 1.0, {0, 0, 1}, {0, 1, 0}, {}});
    return catalog;
}

/// A shipped shader from scenes/shaders.
inline stamps::ShaderSource shipped_shader(const std::string& name) {
    const std::string path = std::string(MSTAMP_SOURCE_DIR) + "/scenes/shaders/" + name;
    return {path, core::read_file(path)};
}

}  // namespace mstamp::test
