// The deformers, step by step on each vertex: position by the map, normal by its cofactor,
// tangent by its Jacobian, in double precision.
#include "stamps/deform.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace mstamp::stamps {

namespace {

/// A vertex in the deformation's coordinates: (s, u, w) along forward, the bend direction
/// and their cross product, measured from the pivot.
struct Local {
    glm::dvec3 p;  // position
    glm::dvec3 n;  // normal (a covector: transformed by the cofactor)
    glm::dvec3 t;  // tangent (a vector: transformed by the Jacobian)
};

struct Extent {
    double s0, s1;
    double length() const { return s1 - s0; }
};

void stretch(Local& v, double k) {
    const double across = 1.0 / std::sqrt(k);
    v.p = {v.p.x * k, v.p.y * across, v.p.z * across};
    v.t = {v.t.x * k, v.t.y * across, v.t.z * across};
    // Cofactor of diag(k, a, a) with a² = 1/k: diag(a², k·a, k·a) = diag(1/k, √k, √k).
    v.n = {v.n.x / k, v.n.y * std::sqrt(k), v.n.z * std::sqrt(k)};
}

void taper(Local& v, const Extent& e, double tau) {
    const double gs = tau / e.length();  // dg/ds
    const double g = 1.0 + tau * (v.p.x - e.s0) / e.length();
    const double u = v.p.y, w = v.p.z;
    // J = [[1,0,0],[gs·u, g, 0],[gs·w, 0, g]]; cofactor = g²·J^-T.
    v.n = {g * g * v.n.x - g * gs * (u * v.n.y + w * v.n.z), g * v.n.y, g * v.n.z};
    v.t = {v.t.x, gs * u * v.t.x + g * v.t.y, gs * w * v.t.x + g * v.t.z};
    v.p = {v.p.x, g * u, g * w};
}

void twist(Local& v, const Extent& e, double phi_total) {
    const double ps = phi_total / e.length();  // dφ/ds
    const double phi = phi_total * (v.p.x - e.s0) / e.length();
    const double c = std::cos(phi), s = std::sin(phi);
    auto rotate = [&](double a, double b) { return glm::dvec2(c * a - s * b, s * a + c * b); };
    const glm::dvec2 q = rotate(v.p.y, v.p.z);
    // J = [[1, 0], [a, R]] with a = ps·(−w', u'); the cofactor (det 1) is J^-T = [[1, −aᵀR], [0, R]].
    const glm::dvec2 nr = rotate(v.n.y, v.n.z);
    v.n = {v.n.x - ps * (-q.y * nr.x + q.x * nr.y), nr.x, nr.y};
    const glm::dvec2 tr = rotate(v.t.y, v.t.z);
    v.t = {v.t.x, tr.x - ps * q.y * v.t.x, tr.y + ps * q.x * v.t.x};
    v.p = {v.p.x, q.x, q.y};
}

void bend(Local& v, const Extent& e, double beta) {
    const double kappa = beta / e.length();
    const double s = v.p.x, u = v.p.y;
    const double theta = kappa * s;
    if (theta == 0.0) return;  // the section through the pivot stays where it is
    const double c = std::cos(theta), sn = std::sin(theta);
    // s' = (1/κ − u)·sin θ, u' = 1/κ − (1/κ − u)·cos θ, written without 1/κ so that a small
    // bend loses no precision: sin θ/κ = s·sin θ/θ, (1 − cos θ)/κ = s·(1 − cos θ)/θ.
    const double arc_s = s * (sn / theta), arc_u = s * (2.0 * std::sin(0.5 * theta) * std::sin(0.5 * theta) / theta);
    v.p = {arc_s - u * sn, arc_u + u * c, v.p.z};
    // The (s, u) block of J is R(θ)·diag(1 − κu, 1); its cofactor R(θ)·diag(1, 1 − κu).
    const double m = 1.0 - kappa * u;
    const glm::dvec2 n(v.n.x, m * v.n.y);
    v.n = {c * n.x - sn * n.y, sn * n.x + c * n.y, m * v.n.z};
    const glm::dvec2 t(m * v.t.x, v.t.y);
    v.t = {c * t.x - sn * t.y, sn * t.x + c * t.y, v.t.z};
}

}  // namespace

void deform(core::Mesh& mesh, const DeformFrame& frame, const Deformation& d) {
    if (d.is_identity() || !(frame.s1 > frame.s0)) return;
    const glm::dvec3 f = glm::normalize(glm::dvec3(frame.forward));
    const glm::dvec3 up = glm::normalize(glm::dvec3(frame.up) - glm::dot(glm::dvec3(frame.up), f) * f);
    // b: up turned by bend_axis about forward (right-handed); c completes the frame.
    const glm::dvec3 b = std::cos(d.bend_axis) * up + std::sin(d.bend_axis) * glm::cross(f, up);
    const glm::dvec3 c = glm::cross(f, b);
    const glm::dvec3 pivot(frame.pivot);
    const double sp = glm::dot(pivot, f);
    const Extent rest{frame.s0 - sp, frame.s1 - sp};
    auto to_local = [&](const glm::dvec3& x) { return glm::dvec3(glm::dot(x, f), glm::dot(x, b), glm::dot(x, c)); };
    auto to_brush = [&](const glm::dvec3& x) { return x.x * f + x.y * b + x.z * c; };
    const bool has_normals = mesh.normals.size() == mesh.positions.size();
    const bool has_tangents = mesh.tangents.size() == mesh.positions.size();
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        Local v;
        v.p = to_local(glm::dvec3(mesh.positions[i]) - pivot);
        v.n = has_normals ? to_local(glm::dvec3(mesh.normals[i])) : glm::dvec3(0.0);
        v.t = has_tangents ? to_local(glm::dvec3(glm::vec3(mesh.tangents[i]))) : glm::dvec3(0.0);
        Extent e = rest;
        if (d.stretch != 1.0) {
            stretch(v, d.stretch);
            e = {e.s0 * d.stretch, e.s1 * d.stretch};
        }
        if (d.taper != 0.0) taper(v, e, d.taper);
        if (d.twist != 0.0) twist(v, e, d.twist);
        if (d.bend != 0.0) bend(v, e, d.bend);
        mesh.positions[i] = glm::vec3(to_brush(v.p) + pivot);
        // A degenerate spot (a taper to a point) keeps its old direction rather than a NaN.
        if (has_normals) {
            const double len = glm::length(v.n);
            if (len > 0.0 && std::isfinite(len)) mesh.normals[i] = glm::vec3(to_brush(v.n / len));
        }
        if (has_tangents) {
            const double len = glm::length(v.t);
            if (len > 0.0 && std::isfinite(len)) {
                const glm::vec3 t(to_brush(v.t / len));
                mesh.tangents[i] = glm::vec4(t, mesh.tangents[i].w);
            }
        }
    }
}

}  // namespace mstamp::stamps
