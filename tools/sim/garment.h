// A procedural T-shirt for the cloth solver: a body tube closed over the shoulders up to a neck
// opening, with a sleeve sewn into a hole on each side. One connected, consistently wound mesh.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace mstamp::sim {

/// The shirt's shape at rest, upright along +Y with its front towards +Z. The body is an
/// elliptic tube of half width radius.x and half depth radius.y from the hem up to the armpits;
/// it widens to `shoulder` at the shoulder line, `height` above the hem, and closes over the
/// shoulders (the yoke, rising `yoke`) to a round neck opening of radius `neck`. Each side has an
/// armhole from the shoulder line down `armhole`, into which a sleeve of `sleeve_length` and
/// cuff radius `sleeve_radius` is sewn, pointing down and out at `sleeve_angle` degrees from
/// the vertical.
struct ClothShirt {
    glm::vec3 center{0.0f};         ///< the middle of the hem
    glm::vec2 radius{0.2f, 0.18f};  ///< body half width (x) and half depth (z)
    float height = 0.6f;
    float shoulder = 0.28f;
    float neck = 0.11f;
    float yoke = 0.08f;
    float armhole = 0.2f;
    float sleeve_length = 0.2f;
    float sleeve_radius = 0.075f;
    float sleeve_angle = 20.0f;
};

/// The shirt as a mesh. The body is a grid of `around` × `rows` vertices before the armholes
/// are cut (row 0 the hem, row rows − 1 the neck, column i at θ = 2π i/around, x = a sin θ,
/// z = b cos θ); `body_vertex` maps grid vertex i + around·j to its index in `positions`, or
/// −1 where an armhole removed it. The sleeves' vertices follow the body's.
struct GarmentMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;  ///< wound so that normals point away from the body
    std::vector<int32_t> body_vertex;
    int around = 0, rows = 0;
    int sleeve_rings = 0;  ///< rings of each sleeve after the armhole, the cuff last
};

/// Builds the shirt with `around` (even, ≥ 8) vertices around the body and `rows` (≥ 6) from
/// hem to neck; the sleeves get rings at about the body's row spacing. `jitter` moves each
/// vertex along its outward direction by up to that many spacings (counter-based, from `seed`).
/// Throws mstamp::Error naming `where` when the shape cannot be cut at this resolution.
GarmentMesh build_shirt(const ClothShirt& shirt, int around, int rows, float jitter, uint64_t seed,
                        const std::string& where);

}  // namespace mstamp::sim
