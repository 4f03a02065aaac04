// Position-based fluids: seeding, jets, density constraints, viscosity and vorticity.
#include "tools/sim/fluid_solver.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <string>

#include "core/error.h"
#include "tools/sim/random.h"

namespace mstamp::sim {
namespace {

constexpr float kPi = 3.14159265358979f;

template <typename Body>
void parallel_range(size_t n, Body&& body) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i < r.end(); ++i) body(i);
                      });
}

/// Two unit vectors completing `d` to an orthonormal basis.
void basis_of(const glm::vec3& d, glm::vec3& e1, glm::vec3& e2) {
    const glm::vec3 helper = std::abs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    e1 = glm::normalize(glm::cross(d, helper));
    e2 = glm::cross(d, e1);
}

/// A unit direction for a coincident pair, antisymmetric in (a, b) so that the pair separates.
glm::vec3 separation_direction(int64_t a, int64_t b) {
    const uint64_t lo = uint64_t(std::min(a, b)), hi = uint64_t(std::max(a, b));
    glm::vec3 d(signed_unit(lo, hi, 0), signed_unit(lo, hi, 1), signed_unit(lo, hi, 2));
    const float len = glm::length(d);
    d = len > 1e-6f ? d / len : glm::vec3(0, 1, 0);
    return a < b ? d : -d;
}

}  // namespace

FluidSolver::FluidSolver(const FluidConfig& config)
    : m_config(config),
      m_h(kKernelRadiusInSpacings * config.spacing),
      m_h2(m_h * m_h),
      m_poly6(315.0f / (64.0f * kPi * std::pow(m_h, 9.0f))),
      m_spiky_grad(-45.0f / (kPi * std::pow(m_h, 6.0f))),
      m_grid(config.domain_min, config.domain_max, kKernelRadiusInSpacings * config.spacing) {
    const glm::vec3 extent = config.domain_max - config.domain_min;
    const float s = config.spacing;
    if (!(extent.x > 2 * s && extent.y > 2 * s && extent.z > 2 * s))
        throw Error(
            config.solver.where + ":/fluid/spacing",
            "spacing " + std::to_string(s) + " is too coarse for the domain (after --scale)");
    const double cells = double(extent.x / m_h) * double(extent.y / m_h) * double(extent.z / m_h);
    if (cells > 2e8)
        throw Error(
            config.solver.where + ":/fluid/spacing",
            "spacing " + std::to_string(s) + " is too fine for the domain (over 2e8 grid cells)");
    m_tiny = 1e-4f * s;
    m_tiny2 = m_tiny * m_tiny;
    m_lo = config.domain_min + glm::vec3(0.5f * s);
    m_hi = config.domain_max - glm::vec3(0.5f * s);

    // Rest density and the rest constraint-gradient norm of an interior lattice particle.
    float rho = 0.0f;
    glm::vec3 grad_self(0.0f);
    float grad_sum = 0.0f;
    for (int k = -2; k <= 2; ++k)
        for (int j = -2; j <= 2; ++j)
            for (int i = -2; i <= 2; ++i) {
                const glm::vec3 d = s * glm::vec3(float(i), float(j), float(k));
                const float r2 = glm::dot(d, d);
                if (r2 >= m_h2) continue;
                const float q = m_h2 - r2;
                rho += m_poly6 * q * q * q;
                if (r2 > 0.0f) {
                    const float r = std::sqrt(r2);
                    const glm::vec3 g = (m_spiky_grad * (m_h - r) * (m_h - r) / r) * d;
                    grad_self += g;
                    grad_sum += glm::dot(g, g);
                }
            }
    m_rest_density = rho;
    const float rest_gradient = (grad_sum + glm::dot(grad_self, grad_self)) / (rho * rho);
    m_epsilon = config.relaxation * rest_gradient;
    const float dq2 = (0.2f * m_h) * (0.2f * m_h);
    m_scorr_w = m_poly6 * std::pow(m_h2 - dq2, 3.0f);
    m_artificial_scale = config.artificial_pressure / rest_gradient;

    for (const FluidBlock& b : config.blocks) seed_block(b);
    m_travel.assign(config.emitters.size(), 0.0);
}

void FluidSolver::seed_block(const FluidBlock& block) {
    const float s = m_config.spacing;
    const glm::ivec3 n =
        glm::max(glm::ivec3(glm::floor((block.max - block.min) / s)), glm::ivec3(1));
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) {
                const int64_t id = m_next_id++;
                glm::vec3 p = block.min + s * (glm::vec3(float(i), float(j), float(k)) + 0.5f);
                for (int a = 0; a < 3; ++a)
                    p[a] += m_config.jitter * s *
                            signed_unit(m_config.solver.seed, uint64_t(id), uint32_t(a));
                m_x.push_back(glm::clamp(p, m_lo, m_hi));
                m_v.push_back(block.velocity);
                m_ids.push_back(id);
                m_birth_seconds.push_back(0.0);
            }
}

void FluidSolver::emit(double t_end) {
    const float s = m_config.spacing;
    for (size_t e = 0; e < m_config.emitters.size(); ++e) {
        const JetEmitter& jet = m_config.emitters[e];
        glm::vec3 e1, e2;
        basis_of(jet.direction, e1, e2);
        const int reach = int(std::floor(jet.radius / s));
        while (m_travel[e] >= double(s)) {
            m_travel[e] -= double(s);
            // The disc left the nozzle m_travel ago and has moved that far since.
            const float along = float(m_travel[e]);
            const double birth = t_end - m_travel[e] / double(jet.speed);
            for (int b = -reach; b <= reach; ++b)
                for (int a = -reach; a <= reach; ++a) {
                    if (float(a * a + b * b) * s * s > jet.radius * jet.radius && (a || b))
                        continue;
                    const int64_t id = m_next_id++;
                    const float ja =
                        m_config.jitter * signed_unit(m_config.solver.seed, uint64_t(id), 0);
                    const float jb =
                        m_config.jitter * signed_unit(m_config.solver.seed, uint64_t(id), 1);
                    const glm::vec3 p = jet.position + jet.direction * along +
                                        s * ((float(a) + ja) * e1 + (float(b) + jb) * e2);
                    m_x.push_back(glm::clamp(p, m_lo, m_hi));
                    m_v.push_back(jet.direction * jet.speed);
                    m_ids.push_back(id);
                    m_birth_seconds.push_back(birth);
                }
        }
    }
}

void FluidSolver::apply_boundaries(glm::vec3& p, const glm::vec3& previous) const {
    if (!m_colliders.empty()) resolve_contacts(m_colliders, 0.5f * m_config.spacing, previous, p);
    p = glm::clamp(p, m_lo, m_hi);
}

void FluidSolver::substep(double dt) {
    const float dtf = float(dt);
    const size_t n = m_x.size();
    const glm::vec3 g = m_config.solver.gravity;
    const float keep = std::exp(-m_config.solver.damping * dtf);
    m_p.resize(n);
    m_dp.resize(n);
    m_lambda.resize(n);
    // Moving colliders stand where they are at the end of the step: a particle pushed out of
    // one takes its surface's normal velocity, and friction acts on the velocity relative to it.
    m_colliders = pose_colliders(m_config.solver.colliders, m_time, m_time + dt);
    parallel_range(n, [&](size_t i) {
        m_v[i] = (m_v[i] + g * dtf) * keep;
        glm::vec3 p = m_x[i] + m_v[i] * dtf;
        apply_boundaries(p, m_x[i]);
        m_p[i] = p;
    });
    m_grid.build(m_p);
    const float inv_rho0 = 1.0f / m_rest_density;
    const float max_dp = kMaxCorrectionInSpacings * m_config.spacing, max_dp2 = max_dp * max_dp;
    for (int it = 0; it < m_config.solver.iterations; ++it) {
        parallel_range(n, [&](size_t i) {
            const glm::vec3 pi = m_p[i];
            float rho = m_poly6 * m_h2 * m_h2 * m_h2;  // the particle itself
            glm::vec3 grad_i(0.0f);
            float grad_sum = 0.0f;
            for (const uint32_t* j = m_grid.begin(i); j != m_grid.end(i); ++j) {
                const glm::vec3 d = pi - m_p[*j];
                const float r2 = glm::dot(d, d);
                if (r2 >= m_h2) continue;
                const float q = m_h2 - r2;
                rho += m_poly6 * q * q * q;
                // Coincident pairs get a gradient of the same size as in the Δp pass.
                const float r = std::max(std::sqrt(r2), m_tiny);
                const float g = m_spiky_grad * (m_h - r) * (m_h - r) * inv_rho0;
                const glm::vec3 grad =
                    r2 > m_tiny2 ? (g / r) * d : g * separation_direction(m_ids[i], m_ids[*j]);
                grad_i += grad;
                grad_sum += g * g;
            }
            // Only compression is resisted: a free surface must not pull particles together.
            const float c = std::max(rho * inv_rho0 - 1.0f, 0.0f);
            m_lambda[i] = -c / (grad_sum + glm::dot(grad_i, grad_i) + m_epsilon);
        });
        parallel_range(n, [&](size_t i) {
            const glm::vec3 pi = m_p[i];
            glm::vec3 dp(0.0f);
            for (const uint32_t* j = m_grid.begin(i); j != m_grid.end(i); ++j) {
                const glm::vec3 d = pi - m_p[*j];
                const float r2 = glm::dot(d, d);
                if (r2 >= m_h2) continue;
                glm::vec3 dir = d;
                float r = std::sqrt(r2);
                if (r2 <= m_tiny2) {
                    // Coincident particles (two clamped into the same wall corner) have no
                    // gradient; separate them along a direction fixed by their ids.
                    dir = separation_direction(m_ids[i], m_ids[*j]) * m_tiny;
                    r = m_tiny;
                }
                float scorr = 0.0f;
                if (m_artificial_scale > 0.0f) {
                    const float q = m_h2 - r * r;
                    const float ratio = m_poly6 * q * q * q / m_scorr_w;
                    scorr = -m_artificial_scale * (ratio * ratio) * (ratio * ratio);
                }
                dp += (m_lambda[i] + m_lambda[*j] + scorr) *
                      (m_spiky_grad * (m_h - r) * (m_h - r) / r) * dir;
            }
            dp *= inv_rho0;
            // A violent impact (a sheet slamming into a wall) can ask for a correction larger
            // than the spacing; applying it whole would turn into a velocity spike.
            const float len2 = glm::dot(dp, dp);
            m_dp[i] = len2 > max_dp2 ? dp * (max_dp / std::sqrt(len2)) : dp;
        });
        parallel_range(n, [&](size_t i) {
            glm::vec3 p = m_p[i] + m_dp[i];
            apply_boundaries(p, m_x[i]);
            m_p[i] = p;
        });
    }
    const float inv_dt = 1.0f / dtf;
    parallel_range(n, [&](size_t i) { m_v[i] = (m_p[i] - m_x[i]) * inv_dt; });

    // Vorticity confinement (eq. 15-16) and XSPH viscosity (eq. 17), both as Jacobi gathers.
    const float vort = m_config.vorticity;
    if (vort > 0.0f) {
        m_omega.resize(n);
        parallel_range(n, [&](size_t i) {
            glm::vec3 w(0.0f);
            for (const uint32_t* j = m_grid.begin(i); j != m_grid.end(i); ++j) {
                const glm::vec3 d = m_p[i] - m_p[*j];
                const float r2 = glm::dot(d, d);
                if (r2 >= m_h2 || r2 <= 1e-12f) continue;
                const float r = std::sqrt(r2);
                // ∇_j W_ij = −∇_i W_ij.
                const glm::vec3 grad_j = -(m_spiky_grad * (m_h - r) * (m_h - r) / r) * d;
                w += glm::cross(m_v[*j] - m_v[i], grad_j);
            }
            m_omega[i] = w * inv_rho0;
        });
        parallel_range(n, [&](size_t i) {
            glm::vec3 eta(0.0f);
            const float wi = glm::length(m_omega[i]);
            for (const uint32_t* j = m_grid.begin(i); j != m_grid.end(i); ++j) {
                const glm::vec3 d = m_p[i] - m_p[*j];
                const float r2 = glm::dot(d, d);
                if (r2 >= m_h2 || r2 <= 1e-12f) continue;
                const float r = std::sqrt(r2);
                eta += (glm::length(m_omega[*j]) - wi) *
                       -(m_spiky_grad * (m_h - r) * (m_h - r) / r) * d;
            }
            const float len = glm::length(eta);
            m_dp[i] =
                len > 1e-9f ? vort * dtf * glm::cross(eta / len, m_omega[i]) : glm::vec3(0.0f);
        });
        parallel_range(n, [&](size_t i) { m_v[i] += m_dp[i]; });
    }
    const float c = m_config.viscosity;
    if (c > 0.0f) {
        parallel_range(n, [&](size_t i) {
            glm::vec3 dv(0.0f);
            for (const uint32_t* j = m_grid.begin(i); j != m_grid.end(i); ++j) {
                const glm::vec3 d = m_p[i] - m_p[*j];
                const float r2 = glm::dot(d, d);
                if (r2 >= m_h2) continue;
                const float q = m_h2 - r2;
                dv += (m_v[*j] - m_v[i]) * (m_poly6 * q * q * q);
            }
            m_dp[i] = m_v[i] + c * inv_rho0 * dv;
        });
        std::swap(m_v, m_dp);
    }
    std::swap(m_x, m_p);
}

void FluidSolver::check_stability() const {
    const float limit = m_config.solver.max_speed;
    for (size_t i = 0; i < m_x.size(); ++i) {
        const float speed = glm::length(m_v[i]);
        const bool finite = std::isfinite(m_x[i].x) && std::isfinite(m_x[i].y) &&
                            std::isfinite(m_x[i].z) && std::isfinite(speed);
        if (!finite || speed > limit) {
            const std::string what =
                finite ? "speed " + std::to_string(speed) + " > max_speed " + std::to_string(limit)
                       : std::string("is not finite");
            throw Error(
                m_config.solver.where,
                "frame " + std::to_string(m_frame) + ": the fluid solver went unstable (particle " +
                    std::to_string(m_ids[i]) + " " + what +
                    "); stopped before writing this frame — try more substeps or iterations");
        }
    }
}

void FluidSolver::advance_frame() {
    const double dt = 1.0 / (m_config.solver.fps * double(m_config.solver.substeps));
    const double start = double(m_frame) / m_config.solver.fps;
    ++m_frame;
    for (int s = 0; s < m_config.solver.substeps; ++s) {
        m_time = start + double(s) * dt;
        if (!m_x.empty()) substep(dt);
        const double t_end = m_time + dt;
        for (size_t e = 0; e < m_config.emitters.size(); ++e) {
            const JetEmitter& jet = m_config.emitters[e];
            // The part of this substep that lies inside the jet's active interval.
            const double active = std::min(t_end, jet.end) - std::max(m_time, jet.start);
            if (active > 0.0) m_travel[e] += active * double(jet.speed);
        }
        emit(t_end);
    }
    m_time = double(m_frame) / m_config.solver.fps;
    check_stability();
}

core::Frame FluidSolver::output_frame() const {
    core::Frame f;
    f.frame = m_frame;
    f.positions = m_x;
    f.velocities = m_v;
    f.ids = m_ids;
    std::vector<float> age(m_x.size());
    for (size_t i = 0; i < age.size(); ++i)
        age[i] = float((m_time - m_birth_seconds[i]) * m_config.solver.fps);
    f.set_attribute("age", std::move(age));
    return f;
}

}  // namespace mstamp::sim
