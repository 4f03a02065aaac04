// XPBD cloth: a rectangular sheet, a tube or a shirt with stretch, shear and bending links, handles and
// obstacles.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "core/frame.h"
#include "tools/sim/sim_config.h"

namespace mstamp::sim {

/// Extended position-based dynamics (Macklin, Müller, Chentanez 2016) with small substeps
/// (Macklin et al. 2019): every substep predicts positions, solves the distance constraints
/// colour by colour (constraints of one colour share no vertex, so they run in parallel and
/// the result is the same for any thread count), resolves contacts and derives velocities.
class ClothSolver {
  public:
    /// Builds the sheet at rest; throws mstamp::Error naming the config when a handle's uv
    /// maps to the same vertex as another handle.
    explicit ClothSolver(const ClothConfig& config);

    /// Advances one frame (1/fps seconds). Throws mstamp::Error naming the config and the
    /// frame when a position becomes non-finite or a speed exceeds max_speed.
    void advance_frame();

    /// Frames advanced so far (0 at rest).
    int frame() const { return m_frame; }
    double time_seconds() const { return m_time; }
    size_t vertex_count() const { return m_x.size(); }

    /// The current state as a mesh frame numbered `frame()`: positions, velocities (units/s),
    /// area-weighted unit normals and the constant triangles.
    core::Frame output_frame() const;

    const std::vector<glm::vec3>& positions() const { return m_x; }
    const std::vector<glm::vec3>& velocities() const { return m_v; }
    /// The vertex held by each handle, in config order.
    const std::vector<uint32_t>& handle_vertices() const { return m_handle_vertex; }
    /// Number of constraint colours (parallel batches per iteration).
    size_t colour_count() const { return m_colour_start.empty() ? 0 : m_colour_start.size() - 1; }

  private:
    struct Link {
        uint32_t a, b;
        float rest;
        float compliance;
    };

    void build_links();
    void build_links_from_triangles();
    void colour_links();
    void substep(double dt);
    void check_stability() const;

    ClothConfig m_config;
    int m_nx, m_ny;
    bool m_wraps;  // a tube: column m_nx − 1 links to column 0
    std::vector<glm::vec3> m_x, m_v, m_prev, m_rest;
    std::vector<float> m_inv_mass;
    std::vector<Link> m_links;  // sorted by colour
    std::vector<float> m_lambda;
    std::vector<size_t> m_colour_start;  // m_links[m_colour_start[c] .. m_colour_start[c+1])
    std::vector<glm::uvec3> m_triangles;
    std::vector<uint32_t> m_handle_vertex;
    std::vector<glm::vec3>
        m_handle_rest_local;  // following handles: the vertex in the node's frame
    std::vector<uint8_t> m_is_handle;
    std::vector<int32_t> m_body_vertex;  // a shirt: body grid vertex → vertex, −1 in an armhole
    int m_frame = 0;
    double m_time = 0.0;
};

}  // namespace mstamp::sim
