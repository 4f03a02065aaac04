// Scenes built in code for the renderer tests and benchmarks (no files needed).
#pragma once

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "render/scene_desc.h"

namespace mstamp::test {

using render::MaterialDesc;
using render::MeshDesc;
using render::SceneDesc;

/// A UV sphere with smooth normals and uvs.
inline MeshDesc sphere_mesh(const glm::vec3& center, float radius, int rings, int segments, int material) {
    MeshDesc m;
    m.name = "sphere";
    m.material = material;
    for (int r = 0; r <= rings; ++r) {
        const float v = float(r) / float(rings);
        const float theta = v * 3.14159265f;
        for (int s = 0; s <= segments; ++s) {
            const float u = float(s) / float(segments);
            const float phi = u * 2.0f * 3.14159265f;
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            m.positions.push_back(center + radius * n);
            m.normals.push_back(n);
            m.uvs.push_back({u, v});
        }
    }
    const unsigned w = unsigned(segments) + 1;
    for (unsigned r = 0; r < unsigned(rings); ++r)
        for (unsigned s = 0; s < unsigned(segments); ++s) {
            const unsigned a = r * w + s, b = a + w;
            // Counter-clockwise seen from outside.
            if (r != 0) m.triangles.push_back({a, a + 1, b});
            if (r + 1 != unsigned(rings)) m.triangles.push_back({a + 1, b + 1, b});
        }
    return m;
}

/// A quad p, p+e1, p+e1+e2, p+e2 (front side where e1 × e2 points), optionally subdivided.
inline MeshDesc quad_mesh(const glm::vec3& p, const glm::vec3& e1, const glm::vec3& e2, int material, int n = 1) {
    MeshDesc m;
    m.name = "quad";
    m.material = material;
    const glm::vec3 normal = glm::normalize(glm::cross(e1, e2));
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float u = float(i) / float(n), v = float(j) / float(n);
            m.positions.push_back(p + u * e1 + v * e2);
            m.normals.push_back(normal);
            m.uvs.push_back({u, v});
        }
    const unsigned w = unsigned(n) + 1;
    for (unsigned j = 0; j < unsigned(n); ++j)
        for (unsigned i = 0; i < unsigned(n); ++i) {
            const unsigned a = j * w + i;
            m.triangles.push_back({a, a + 1, a + w + 1});
            m.triangles.push_back({a, a + w + 1, a + w});
        }
    return m;
}

inline MaterialDesc lambert(const glm::vec3& color, const std::string& name = "lambert") {
    MaterialDesc m;
    m.name = name;
    m.type = MaterialDesc::Type::Lambert;
    m.base_color = color;
    return m;
}

/// A closed box [-1,1]³ seen from the front (z = +1 open side replaced by the camera), with a
/// red left wall, a green right wall, white others and a square area light under the ceiling.
inline SceneDesc cornell_box(int size, int samples) {
    SceneDesc s;
    s.materials = {lambert({0.75f, 0.75f, 0.75f}, "white"), lambert({0.7f, 0.12f, 0.1f}, "red"),
                   lambert({0.12f, 0.6f, 0.15f}, "green"), lambert({0.0f, 0.0f, 0.0f}, "light")};
    s.materials[3].emission = glm::vec3(12.0f, 11.0f, 9.0f);
    s.meshes.push_back(quad_mesh({-1, -1, 1}, {2, 0, 0}, {0, 0, -2}, 0));     // floor (up)
    s.meshes.push_back(quad_mesh({-1, 1, -1}, {2, 0, 0}, {0, 0, 2}, 0));      // ceiling (down)
    s.meshes.push_back(quad_mesh({-1, -1, -1}, {2, 0, 0}, {0, 2, 0}, 0));     // back (towards +z)
    s.meshes.push_back(quad_mesh({-1, -1, 1}, {0, 0, -2}, {0, 2, 0}, 1));     // left (towards +x)
    s.meshes.push_back(quad_mesh({1, -1, -1}, {0, 0, 2}, {0, 2, 0}, 2));      // right (towards -x)
    s.meshes.push_back(quad_mesh({-0.3f, 0.999f, -0.3f}, {0.6f, 0, 0}, {0, 0, 0.6f}, 3));  // light (down)
    s.meshes.push_back(sphere_mesh({-0.4f, -0.6f, -0.2f}, 0.4f, 16, 32, 0));
    s.meshes.push_back(sphere_mesh({0.45f, -0.65f, 0.3f}, 0.35f, 16, 32, 0));
    s.camera.position = {0, 0, 3.4f};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_degrees = 40;
    s.settings.width = s.settings.height = size;
    s.settings.samples = samples;
    s.settings.max_depth = 6;
    return s;
}

}  // namespace mstamp::test

namespace mstamp::test {

/// A 64×64 glass sphere with coloured absorption on a two-material checker floor, under a sky
/// and a sun.
inline SceneDesc glass_sphere_scene(int size, int samples) {
    SceneDesc s;
    s.materials = {lambert({0.8f, 0.8f, 0.75f}, "light_tile"), lambert({0.15f, 0.15f, 0.2f}, "dark_tile")};
    MaterialDesc glass;
    glass.name = "glass";
    glass.type = MaterialDesc::Type::Dielectric;
    glass.ior = 1.5f;
    glass.roughness = 0;
    glass.absorption = {0.1f, 0.6f, 1.2f};
    s.materials.push_back(glass);
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i)
            s.meshes.push_back(quad_mesh({-4.0f + float(i), 0.0f, 4.0f - float(j)}, {1, 0, 0}, {0, 0, -1}, (i + j) % 2));
    render::SphereSetDesc ball;
    ball.name = "ball";
    ball.centers = {{0, 1, 0}};
    ball.radii = {1};
    ball.material = 2;
    s.spheres = {ball};
    render::SunDesc sun;
    sun.direction = {-1, -2, -0.5f};
    sun.irradiance = 3;
    sun.angular_diameter_degrees = 2;
    s.suns = {sun};
    s.environment.type = render::EnvironmentDesc::Type::Sky;
    s.camera.position = {0, 2.5f, 5};
    s.camera.look_at = {0, 0.8f, 0};
    s.camera.fov_degrees = 40;
    s.settings.width = s.settings.height = size;
    s.settings.samples = samples;
    s.settings.max_depth = 12;
    return s;
}

/// A glTF-like asset: a sphere with a metallic-roughness material whose base colour and
/// metallic/roughness come from textures (paths given), on a grey floor under an environment.
inline SceneDesc textured_asset_scene(int size, int samples, const std::string& base_color_texture,
                                      const std::string& metallic_roughness_texture) {
    SceneDesc s;
    MaterialDesc mat;
    mat.name = "asset";
    mat.type = MaterialDesc::Type::MetallicRoughness;
    mat.base_color = glm::vec3(1.0f);
    mat.metallic = 1;
    mat.roughness = 1;
    mat.base_color_texture = base_color_texture;
    mat.metallic_roughness_texture = metallic_roughness_texture;
    s.materials = {lambert({0.5f, 0.5f, 0.5f}, "floor"), mat};
    s.meshes.push_back(quad_mesh({-5, 0, 5}, {10, 0, 0}, {0, 0, -10}, 0));
    s.meshes.push_back(sphere_mesh({0, 1, 0}, 1, 24, 48, 1));
    s.environment.type = render::EnvironmentDesc::Type::Sky;
    render::SunDesc sun;
    sun.direction = {1, -1.5f, -1};
    sun.irradiance = 2;
    s.suns = {sun};
    s.camera.position = {0, 1.8f, 4};
    s.camera.look_at = {0, 0.9f, 0};
    s.camera.fov_degrees = 40;
    s.settings.width = s.settings.height = size;
    s.settings.samples = samples;
    s.settings.max_depth = 6;
    return s;
}

}  // namespace mstamp::test
