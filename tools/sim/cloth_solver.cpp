// XPBD cloth: link construction, greedy colouring, substeps and stability checks.
#include "tools/sim/cloth_solver.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <map>
#include <utility>
#include <glm/geometric.hpp>
#include <string>

#include "core/error.h"
#include "core/mesh_geometry.h"
#include "tools/sim/collider_motion.h"
#include "tools/sim/garment.h"
#include "tools/sim/random.h"

namespace mstamp::sim {

ClothSolver::ClothSolver(const ClothConfig& config)
    : m_config(config), m_nx(config.grid.x), m_ny(config.grid.y), m_wraps(config.tube.has_value() || config.shirt.has_value()) {
    if (config.shirt) {
        GarmentMesh shirt = build_shirt(*config.shirt, m_nx, m_ny, config.jitter,
                                        config.solver.seed, config.solver.where + ":/cloth/shirt");
        m_x = std::move(shirt.positions);
        m_triangles = std::move(shirt.triangles);
        m_body_vertex = std::move(shirt.body_vertex);
    } else if (config.tube) {
        m_x.resize(size_t(m_nx) * size_t(m_ny));
        const ClothTube& tube = *config.tube;
        const float dy = tube.height / float(m_ny - 1);
        const float around = 2.0f * float(M_PI) * tube.radius / float(m_nx);
        const float spacing = std::min(dy, around);
        for (int j = 0; j < m_ny; ++j)
            for (int i = 0; i < m_nx; ++i) {
                const size_t k = size_t(i) + size_t(m_nx) * size_t(j);
                const float theta = 2.0f * float(M_PI) * float(i) / float(m_nx);
                const glm::vec3 out(std::sin(theta), 0.0f, std::cos(theta));
                m_x[k] = tube.center + glm::vec3(0.0f, dy * float(j), 0.0f) +
                         out * (tube.radius +
                                config.jitter * spacing * signed_unit(config.solver.seed, k, 0));
            }
    } else {
        m_x.resize(size_t(m_nx) * size_t(m_ny));
        const glm::vec3 du = config.u / float(m_nx - 1);
        const glm::vec3 dv = config.v / float(m_ny - 1);
        const glm::vec3 sheet_normal = glm::normalize(glm::cross(config.u, config.v));
        const float spacing = std::min(glm::length(du), glm::length(dv));
        for (int j = 0; j < m_ny; ++j)
            for (int i = 0; i < m_nx; ++i) {
                const size_t k = size_t(i) + size_t(m_nx) * size_t(j);
                m_x[k] = config.corner + du * float(i) + dv * float(j) +
                         sheet_normal *
                             (config.jitter * spacing * signed_unit(config.solver.seed, k, 0));
            }
    }
    const size_t n = m_x.size();
    m_rest = m_x;
    m_prev = m_x;
    m_v.assign(n, config.velocity);

    // Triangles with alternating diagonals, so that the sheet has no preferred shear direction.
    // A tube's last column joins its first (nx is even, so the alternation carries across).
    // (A shirt's triangles came with its mesh.)
    const int columns = m_wraps ? m_nx : m_nx - 1;
    for (int j = 0; j + 1 < m_ny && !config.shirt; ++j)
        for (int i = 0; i < columns; ++i) {
            const uint32_t a = uint32_t(i + m_nx * j), b = uint32_t((i + 1) % m_nx + m_nx * j),
                           c = a + uint32_t(m_nx), d = b + uint32_t(m_nx);
            if ((i + j) % 2 == 0) {
                m_triangles.push_back({a, b, d});
                m_triangles.push_back({a, d, c});
            } else {
                m_triangles.push_back({a, b, c});
                m_triangles.push_back({b, d, c});
            }
        }
    std::vector<float> mass(n, 0.0f);
    for (const glm::uvec3& t : m_triangles) {
        const float area = 0.5f * glm::length(glm::cross(m_x[t.y] - m_x[t.x], m_x[t.z] - m_x[t.x]));
        for (int k = 0; k < 3; ++k) mass[t[k]] += config.density * area / 3.0f;
    }
    m_inv_mass.resize(n);
    for (size_t k = 0; k < n; ++k) m_inv_mass[k] = 1.0f / mass[k];

    m_is_handle.assign(n, 0);
    for (size_t h = 0; h < config.handles.size(); ++h) {
        const glm::vec2 uv = config.handles[h].uv;
        const int i = m_wraps ? int(std::lround(uv.x * float(m_nx))) % m_nx
                              : int(std::lround(uv.x * float(m_nx - 1)));
        const int j = int(std::lround(uv.y * float(m_ny - 1)));
        uint32_t k = uint32_t(i + m_nx * j);
        if (config.shirt) {
            // On a shirt (u, v) is on the body's grid, whose armholes have no vertices.
            if (m_body_vertex[k] < 0)
                throw Error(config.solver.where + ":/handles/" + std::to_string(h) + "/uv",
                            "lies in an armhole of the shirt");
            k = uint32_t(m_body_vertex[k]);
        }
        if (m_is_handle[k])
            throw Error(config.solver.where + ":/handles/" + std::to_string(h) + "/uv",
                        "holds the same vertex as an earlier handle at this resolution");
        m_is_handle[k] = 1;
        m_inv_mass[k] = 0.0f;
        m_v[k] = glm::vec3(0.0f);
        m_handle_vertex.push_back(k);
        // A following handle keeps its place in the node's frame at t = 0.
        m_handle_rest_local.push_back(
            config.handles[h].follow ? config.handles[h].follow->frame_at(0.0).apply_inverse(m_x[k])
                                     : glm::vec3(0.0f));
    }
    if (config.shirt)
        build_links_from_triangles();
    else
        build_links();
    colour_links();
    m_lambda.assign(m_links.size(), 0.0f);
}

void ClothSolver::build_links() {
    // Around a tube, column nx is column 0 again.
    auto add = [&](int i0, int j0, int i1, int j1, float compliance) {
        const uint32_t a = uint32_t(i0 % m_nx + m_nx * j0), b = uint32_t(i1 % m_nx + m_nx * j1);
        m_links.push_back({a, b, glm::length(m_rest[a] - m_rest[b]), compliance});
    };
    const ClothConfig& c = m_config;
    const int wrap = m_wraps ? m_nx : 0;
    for (int j = 0; j < m_ny; ++j)
        for (int i = 0; i < m_nx; ++i) {
            if (i + 1 < m_nx + wrap) add(i, j, i + 1, j, c.stretch_compliance);
            if (j + 1 < m_ny) add(i, j, i, j + 1, c.stretch_compliance);
            if (i + 1 < m_nx + wrap && j + 1 < m_ny) {
                // The diagonal that is a triangle edge keeps its length like the grid edges;
                // the crossing one resists shear and folds along the other diagonal.
                const bool main_diagonal_is_edge = (i + j) % 2 == 0;
                add(i, j, i + 1, j + 1,
                    main_diagonal_is_edge ? c.stretch_compliance : c.shear_compliance);
                add(i + 1, j, i, j + 1,
                    main_diagonal_is_edge ? c.shear_compliance : c.stretch_compliance);
            }
            if (i + 2 < m_nx + wrap) add(i, j, i + 2, j, c.bend_compliance);
            if (j + 2 < m_ny) add(i, j, i, j + 2, c.bend_compliance);
        }
}

void ClothSolver::build_links_from_triangles() {
    // Every edge keeps its length. Across each edge shared by two triangles, a link joins the
    // two vertices opposite it: where they are about as far apart as the edge is long (the
    // other diagonal of a quad) it resists shear; where farther (across a row or a column) it
    // resists bending. On a grid this gives the same kinds of links as build_links().
    const ClothConfig& c = m_config;
    std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> opposite;
    for (const glm::uvec3& t : m_triangles)
        for (int e = 0; e < 3; ++e) {
            const uint32_t a = t[e], b = t[(e + 1) % 3];
            opposite[{std::min(a, b), std::max(a, b)}].push_back(t[(e + 2) % 3]);
        }
    for (const auto& [edge, across] : opposite) {
        const float edge_length = glm::length(m_rest[edge.first] - m_rest[edge.second]);
        m_links.push_back({edge.first, edge.second, edge_length, c.stretch_compliance});
        if (across.size() != 2) continue;
        const float rest = glm::length(m_rest[across[0]] - m_rest[across[1]]);
        m_links.push_back({std::min(across[0], across[1]), std::max(across[0], across[1]), rest,
                           rest < 1.5f * edge_length ? c.shear_compliance : c.bend_compliance});
    }
}

void ClothSolver::colour_links() {
    // Greedy colouring in link order: each link takes the smallest colour free at both ends.
    std::vector<uint64_t> used(m_x.size(), 0);
    std::vector<int> colour(m_links.size());
    int colours = 0;
    for (size_t l = 0; l < m_links.size(); ++l) {
        const uint64_t taken = used[m_links[l].a] | used[m_links[l].b];
        int c = 0;
        while (c < 64 && (taken >> c) & 1u) ++c;
        MSTAMP_CHECK(c < 64);
        colour[l] = c;
        used[m_links[l].a] |= uint64_t(1) << c;
        used[m_links[l].b] |= uint64_t(1) << c;
        colours = std::max(colours, c + 1);
    }
    std::vector<Link> sorted;
    sorted.reserve(m_links.size());
    m_colour_start.assign(1, 0);
    for (int c = 0; c < colours; ++c) {
        for (size_t l = 0; l < m_links.size(); ++l)
            if (colour[l] == c) sorted.push_back(m_links[l]);
        m_colour_start.push_back(sorted.size());
    }
    m_links = std::move(sorted);
}

void ClothSolver::substep(double dt) {
    const size_t n = m_x.size();
    const float dtf = float(dt);
    const float keep = std::exp(-m_config.solver.damping * dtf);
    const glm::vec3 g = m_config.solver.gravity;
    const double t_next = m_time + dt;
    // Moving colliders stand where they are at the end of the step; contacts slide relative
    // to how their surface moved during it.
    const std::vector<PosedCollider> colliders =
        pose_colliders(m_config.solver.colliders, m_time, t_next);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k < r.end(); ++k) {
            m_prev[k] = m_x[k];
            if (m_inv_mass[k] > 0.0f) {
                m_v[k] = (m_v[k] + g * dtf) * keep;
                m_x[k] += m_v[k] * dtf;
            }
        }
    });
    if (!m_config.solver.colliders.empty()) {
        // Friction acts on the predicted (inertial) motion only: applied after the constraint
        // solve it would also undo the constraints' corrections and lock stretched edges in.
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t k = r.begin(); k < r.end(); ++k)
                    if (m_inv_mass[k] > 0.0f)
                        resolve_contacts(colliders, m_config.thickness, m_prev[k], m_x[k]);
            });
    }
    for (size_t h = 0; h < m_handle_vertex.size(); ++h) {
        const ClothHandle& handle = m_config.handles[h];
        if (handle.follow) {
            const uint32_t k = m_handle_vertex[h];
            m_x[k] = handle.follow->frame_at(t_next).apply(m_handle_rest_local[h]);
            continue;
        }
        const double w = 2.0 * M_PI * double(handle.frequency);
        const double offset =
            std::sin(w * t_next + double(handle.phase)) - std::sin(double(handle.phase));
        m_x[m_handle_vertex[h]] =
            m_rest[m_handle_vertex[h]] + handle.axis * float(double(handle.amplitude) * offset);
    }
    std::fill(m_lambda.begin(), m_lambda.end(), 0.0f);
    const float inv_dt2 = 1.0f / (dtf * dtf);
    for (int it = 0; it < m_config.solver.iterations; ++it) {
        for (size_t c = 0; c + 1 < m_colour_start.size(); ++c) {
            tbb::parallel_for(
                tbb::blocked_range<size_t>(m_colour_start[c], m_colour_start[c + 1], 256),
                [&](const tbb::blocked_range<size_t>& r) {
                    for (size_t l = r.begin(); l < r.end(); ++l) {
                        const Link& link = m_links[l];
                        const float wa = m_inv_mass[link.a], wb = m_inv_mass[link.b];
                        const float alpha = link.compliance * inv_dt2;
                        const float denom = wa + wb + alpha;
                        if (denom <= 0.0f) continue;
                        const glm::vec3 d = m_x[link.a] - m_x[link.b];
                        const float len = glm::length(d);
                        if (len < 1e-12f) continue;
                        const float constraint = len - link.rest;
                        const float dlambda = (-constraint - alpha * m_lambda[l]) / denom;
                        m_lambda[l] += dlambda;
                        const glm::vec3 dir = d / len;
                        m_x[link.a] += (wa * dlambda) * dir;
                        m_x[link.b] -= (wb * dlambda) * dir;
                    }
                });
        }
        if (!m_handle_vertex.empty()) {
            // Long-range attachments (Kim, Chentanez, Müller 2012): no vertex may be farther
            // from a handle than its distance across the flat sheet at rest. This carries the
            // handles' pull through the whole sheet at once instead of edge by edge, which
            // keeps the edges next to a point handle from stretching under the sheet's weight.
            tbb::parallel_for(tbb::blocked_range<size_t>(0, n),
                              [&](const tbb::blocked_range<size_t>& r) {
                                  for (size_t k = r.begin(); k < r.end(); ++k) {
                                      if (m_inv_mass[k] == 0.0f) continue;
                                      for (uint32_t h : m_handle_vertex) {
                                          const float limit = glm::length(m_rest[k] - m_rest[h]);
                                          const glm::vec3 d = m_x[k] - m_x[h];
                                          const float len = glm::length(d);
                                          if (len > limit) m_x[k] = m_x[h] + d * (limit / len);
                                      }
                                  }
                              });
        }
        if (!m_config.solver.colliders.empty()) {
            tbb::parallel_for(tbb::blocked_range<size_t>(0, n),
                              [&](const tbb::blocked_range<size_t>& r) {
                                  for (size_t k = r.begin(); k < r.end(); ++k) {
                                      if (m_inv_mass[k] == 0.0f) continue;
                                      push_out(colliders, m_config.thickness, m_x[k]);
                                  }
                              });
        }
    }
    const float inv_dt = 1.0f / dtf;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k < r.end(); ++k) m_v[k] = (m_x[k] - m_prev[k]) * inv_dt;
    });
    m_time = t_next;
}

void ClothSolver::check_stability() const {
    const float limit = m_config.solver.max_speed;
    for (size_t k = 0; k < m_x.size(); ++k) {
        const float speed = glm::length(m_v[k]);
        const bool finite = std::isfinite(m_x[k].x) && std::isfinite(m_x[k].y) &&
                            std::isfinite(m_x[k].z) && std::isfinite(speed);
        if (!finite || speed > limit) {
            char msg[256];
            std::snprintf(
                msg, sizeof msg,
                "frame %d: the cloth solver went unstable (vertex %zu %s); stopped before "
                "writing this frame — try more substeps or larger compliances",
                m_frame, k,
                finite
                    ? ("speed " + std::to_string(speed) + " > max_speed " + std::to_string(limit))
                          .c_str()
                    : "is not finite");
            throw Error(m_config.solver.where, msg);
        }
    }
}

void ClothSolver::advance_frame() {
    const double dt = 1.0 / (m_config.solver.fps * double(m_config.solver.substeps));
    const double start = double(m_frame) / m_config.solver.fps;
    ++m_frame;
    for (int s = 0; s < m_config.solver.substeps; ++s) {
        // Times are recomputed from the frame so that long runs do not drift.
        m_time = start + double(s) * dt;
        substep(dt);
    }
    m_time = double(m_frame) / m_config.solver.fps;
    check_stability();
}

core::Frame ClothSolver::output_frame() const {
    core::Frame f;
    f.frame = m_frame;
    f.positions = m_x;
    f.velocities = m_v;
    f.triangles = m_triangles;
    f.normals = core::vertex_normals(m_x, m_triangles);
    // A vertex on degenerate faces only gets +Y rather than no normal.
    for (glm::vec3& n : f.normals)
        if (n == glm::vec3(0.0f)) n = glm::vec3(0, 1, 0);
    return f;
}

}  // namespace mstamp::sim
