// Scenario configs of the demo simulators (scenes/sims/*.json): parsed, validated records.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tools/sim/colliders.h"
#include "tools/sim/garment.h"

namespace mstamp::sim {

/// Settings shared by both solvers.
struct SolverSettings {
    std::string where;   ///< the config file, for messages
    std::string name;    ///< scenario name (the file's stem unless given)
    int frames = 120;    ///< frames to simulate (output frames 1..frames)
    double fps = 24.0;   ///< frames per second
    uint64_t seed = 1;   ///< seeds the small symmetry-breaking jitter
    int substeps = 10;   ///< solver steps per frame
    int iterations = 2;  ///< constraint iterations per substep
    glm::vec3 gravity{0.0f, -9.81f, 0.0f};
    float damping = 0.0f;    ///< velocity damping rate, 1/s
    float max_speed = 0.0f;  ///< speed above which the run is declared unstable
    std::vector<Collider> colliders;
};

struct ColliderMotion;

/// A cloth vertex driven along a path starting where the vertex rests:
/// rest + axis · amplitude · (sin(2π frequency t + phase) − sin(phase)). Amplitude 0 pins it.
/// With `follow` (a glTF node's motion) it is carried rigidly by the node instead:
/// F(t) · F(0)⁻¹ · rest, F the node's frame.
struct ClothHandle {
    std::shared_ptr<const ColliderMotion> follow;
    glm::vec2 uv{0.0f};       ///< position on the sheet in [0,1]²; the nearest vertex is held
    glm::vec3 axis{0, 1, 0};  ///< unit direction of the motion
    float amplitude = 0.0f;   ///< scene units
    float frequency = 0.0f;   ///< Hz
    float phase = 0.0f;       ///< radians
};

/// An open tube (a garment) around the vertical through `center`, from its height up
/// `height`: vertex (i, j) starts at center + (r sin θ, height · j/(ny−1), r cos θ), θ = 2π i/nx;
/// the u direction wraps around (u = 1 is u = 0 again).
struct ClothTube {
    glm::vec3 center{0.0f};  ///< the middle of the bottom rim
    float radius = 0.2f;
    float height = 0.5f;
};

/// A rectangular sheet: vertex (i, j) starts at corner + u·i/(nx−1) + v·j/(ny−1); or a tube.
struct ClothConfig {
    SolverSettings solver;
    glm::ivec2 grid{100, 100};  ///< vertices along u and v (≥ 2 each; a tube: nx even, ≥ 4)
    glm::vec3 corner{0.0f};
    glm::vec3 u{1, 0, 0};
    glm::vec3 v{0, 0, 1};
    std::optional<ClothTube> tube;  ///< when set, the cloth is this tube (corner, u, v unused)
    /// When set, the cloth is this shirt: grid is its vertices around and rows from hem to neck
    /// (corner, u, v unused; handles' uv lie on the body's grid, u around, v up).
    std::optional<ClothShirt> shirt;
    float density = 0.2f;           ///< kg per square scene unit
    float stretch_compliance =
        0.0f;  ///< XPBD compliance (m/N) of the triangle edges (0 = inextensible)
    float shear_compliance =
        1.0f;  ///< compliance of the quad diagonals that are not triangle edges
    float bend_compliance =
        1.0f;                  ///< compliance of the skip-one bending links along rows and columns
    float thickness = 0.01f;   ///< collision offset from obstacles
    float jitter = 0.0f;       ///< initial random normal offset, in grid spacings
    glm::vec3 velocity{0.0f};  ///< initial velocity of every free vertex
    std::vector<ClothHandle> handles;
};

/// A box of fluid filled at the particle spacing, with an initial velocity.
struct FluidBlock {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};
    glm::vec3 velocity{0.0f};
};

/// A circular jet: emits discs of particles through `position` along `direction` at `speed`
/// while start ≤ t < end (seconds).
struct JetEmitter {
    glm::vec3 position{0.0f};
    glm::vec3 direction{1, 0, 0};  ///< unit
    float speed = 1.0f;
    float radius = 0.1f;
    double start = 0.0;
    double end = 1.0;
};

/// A position-based fluid in a closed box.
struct FluidConfig {
    SolverSettings solver;
    float spacing = 0.05f;       ///< rest particle spacing; the kernel radius is 2 spacings
    glm::vec3 domain_min{0.0f};  ///< the container: no particle ever leaves it
    glm::vec3 domain_max{1.0f};
    float viscosity = 0.01f;  ///< XSPH viscosity coefficient
    float relaxation = 1.0f;  ///< constraint regularisation ε, relative to a rest particle's Σ|∇C|²
    float artificial_pressure = 0.0f;  ///< s_corr strength k (Macklin & Müller 2013, eq. 13), in
                                       ///< units of a rest compression
    float vorticity = 0.0f;            ///< vorticity confinement strength ε (eq. 16), 1/s units
    float jitter = 0.02f;              ///< random offset of seeded particles, in spacings
    std::vector<FluidBlock> blocks;
    std::vector<JetEmitter> emitters;
};

/// The "type" of a config file ("cloth" or "fluid"); throws mstamp::Error naming the file.
std::string scenario_type(const std::string& path);

/// Loads and validates a config. Every key is consumed: unknown keys, wrong types and
/// out-of-range values throw mstamp::Error located as "file.json:/json/pointer".
ClothConfig load_cloth_config(const std::string& path);
FluidConfig load_fluid_config(const std::string& path);

/// The same from JSON text; `where` names it in errors.
ClothConfig parse_cloth_config(const std::string& text, const std::string& where);
FluidConfig parse_fluid_config(const std::string& text, const std::string& where);

/// Trades resolution for speed: the cloth grid's cell count is multiplied by `scale` per axis
/// (at least 3 vertices per side; a tube keeps an even count ≥ 4 around); the fluid's spacing is
/// divided by it. `scale` must be > 0.
void apply_scale(ClothConfig& config, double scale);
void apply_scale(FluidConfig& config, double scale);

}  // namespace mstamp::sim
