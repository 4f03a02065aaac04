// Position-based fluids (Macklin & Müller 2013) in a closed box with obstacles and jets.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "core/frame.h"
#include "tools/sim/neighbour_grid.h"
#include "tools/sim/sim_config.h"

namespace mstamp::sim {

/// A particle liquid solved as density constraints. Every update is a Jacobi gather over
/// neighbour lists in a fixed order, so a run gives the same bytes for any thread count.
/// Particles never leave the domain box (they are clamped half a spacing inside its walls).
class FluidSolver {
  public:
    /// The SPH kernel radius in particle spacings.
    static constexpr float kKernelRadiusInSpacings = 2.0f;
    /// The largest position correction one constraint iteration applies, in spacings.
    static constexpr float kMaxCorrectionInSpacings = 0.5f;

    /// Seeds the blocks (ids 0..n−1 in block order, x fastest); throws mstamp::Error naming
    /// the config when the spacing is too coarse for the domain.
    explicit FluidSolver(const FluidConfig& config);

    /// Advances one frame (1/fps seconds), emitting from the jets. Throws mstamp::Error
    /// naming the config and the frame when a value becomes non-finite or a speed exceeds
    /// max_speed.
    void advance_frame();

    int frame() const { return m_frame; }
    double time_seconds() const { return m_time; }
    size_t size() const { return m_x.size(); }

    /// The current particles as a frame numbered `frame()`: positions, velocities (units/s),
    /// ids and an `age` attribute (frames since emission).
    core::Frame output_frame() const;

    const std::vector<glm::vec3>& positions() const { return m_x; }
    const std::vector<glm::vec3>& velocities() const { return m_v; }
    const std::vector<int64_t>& ids() const { return m_ids; }
    /// The kernel sum Σ W of a particle inside a perfect lattice at the spacing: the rest density.
    float rest_density() const { return m_rest_density; }

  private:
    void seed_block(const FluidBlock& block);
    void emit(double t_end);
    void apply_boundaries(glm::vec3& p, const glm::vec3& previous) const;
    void substep(double dt);
    void check_stability() const;

    FluidConfig m_config;
    float m_h, m_h2;
    float m_poly6, m_spiky_grad;
    float m_rest_density;
    float m_epsilon;           // constraint regularisation
    float m_scorr_w;           // W at the artificial-pressure reference distance
    float m_artificial_scale;  // s_corr strength in λ units
    float m_tiny, m_tiny2;     // distance below which two particles count as coincident
    glm::vec3 m_lo, m_hi;      // the domain shrunk by the particle radius
    std::vector<glm::vec3> m_x, m_v, m_p, m_dp, m_omega;
    std::vector<float> m_lambda;
    std::vector<double> m_birth_seconds;
    std::vector<int64_t> m_ids;
    std::vector<double> m_travel;            // per jet: distance its newest disc has moved
    std::vector<PosedCollider> m_colliders;  // posed for the current substep
    NeighbourGrid m_grid;
    int64_t m_next_id = 0;
    int m_frame = 0;
    double m_time = 0.0;
};

}  // namespace mstamp::sim
