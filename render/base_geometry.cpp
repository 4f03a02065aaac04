// Base geometry of a frame: mesh (smooth normals), spheres or surfaced particles.
#include "render/base_geometry.h"

#include <cmath>

#include "core/error.h"
#include "core/mesh_geometry.h"

namespace mstamp::render {

SurfacingStats add_base_geometry(const core::Frame& frame, const BaseDesc& base, const std::string& where,
                                 SceneDesc& scene) {
    SurfacingStats stats;
    switch (base.mode) {
        case BaseMode::Hidden: break;
        case BaseMode::Mesh: {
            if (!frame.is_mesh())
                throw Error(where, "base mode 'mesh' needs a mesh frame, this one has " +
                                       std::to_string(frame.size()) + " points and no triangles");
            frame.validate(where);
            MeshDesc m;
            m.name = "base";
            m.material = base.material;
            m.positions = frame.positions;
            m.triangles = frame.triangles;
            m.normals = frame.has_normals() ? frame.normals : core::vertex_normals(m.positions, m.triangles);
            // Vertices on no (or only degenerate) faces get any unit normal: they are not seen.
            for (glm::vec3& n : m.normals)
                if (!(glm::dot(n, n) > 0) || !std::isfinite(n.x + n.y + n.z)) n = glm::vec3(0, 1, 0);
            scene.meshes.push_back(std::move(m));
            break;
        }
        case BaseMode::Spheres: {
            if (!std::isfinite(base.sphere_radius) || base.sphere_radius <= 0)
                throw Error(where, "sphere radius must be finite and > 0, got " + std::to_string(base.sphere_radius));
            frame.validate(where);
            SphereSetDesc s;
            s.name = "base";
            s.material = base.material;
            s.centers = frame.positions;
            s.radii.assign(frame.size(), base.sphere_radius);
            scene.spheres.push_back(std::move(s));
            break;
        }
        case BaseMode::Surface:
            scene.meshes.push_back(surface_particles(frame.positions, base.surfacing, base.material, where, &stats));
            break;
    }
    return stats;
}

}  // namespace mstamp::render
