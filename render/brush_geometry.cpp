// glTF metallic-roughness materials → MaterialDesc (textures in memory), mesh parts → meshes.
#include "render/brush_geometry.h"

#include <unordered_map>

#include "core/error.h"
#include "core/io/gltf_asset.h"
#include "render/embree_scene.h"
#include "render/image_io.h"
#include "stamps/gltf_brush.h"

namespace mstamp::render {

namespace {

// Stores image `image` of `asset` in `textures` (once per colour space and alpha treatment)
// and returns the path a MaterialDesc names it by.
std::string add_image(const core::GltfAsset& asset, int image, bool is_srgb, const core::GltfMaterial* alpha_of,
                      TextureCache& textures) {
    const core::GltfImage& img = asset.images.at(size_t(image));
    std::string path = asset.path + "#image/" + std::to_string(image);
    float cutoff = -1;  // < 0: alpha as stored
    bool opaque = false;
    if (alpha_of) {
        if (alpha_of->alpha_mode == core::GltfAlphaMode::Opaque) {
            opaque = true;
            path += "/opaque";
        } else if (alpha_of->alpha_mode == core::GltfAlphaMode::Mask) {
            cutoff = alpha_of->alpha_cutoff;
            path += "/mask=" + std::to_string(cutoff);
        }
    }
    std::vector<glm::vec4> texels(size_t(img.width) * size_t(img.height));
    for (size_t i = 0; i < texels.size(); ++i) {
        glm::vec4 t;
        for (int c = 0; c < 4; ++c) t[c] = float(img.rgba[4 * i + size_t(c)]) / 255.0f;
        if (is_srgb)
            for (int c = 0; c < 3; ++c) t[c] = srgb_to_linear(t[c]);
        if (opaque) t.w = 1;
        // MASK compares the final alpha (factor × texel) with the cutoff.
        if (cutoff >= 0) t.w = alpha_of->base_color.w * t.w >= cutoff ? 1.0f : 0.0f;
        texels[i] = t;
    }
    textures.add(path, is_srgb, std::make_unique<Texture>(img.width, img.height, std::move(texels)));
    return path;
}

MaterialDesc gltf_material(const core::GltfAsset& asset, size_t index, TextureCache& textures) {
    const core::GltfMaterial& g = asset.materials[index];
    MaterialDesc m;
    m.name = g.name.empty() ? asset.path + "#material/" + std::to_string(index) : g.name;
    m.type = MaterialDesc::Type::MetallicRoughness;
    m.base_color = glm::vec3(g.base_color);
    m.metallic = g.metallic;
    m.roughness = g.roughness;
    m.emission = g.emissive;
    switch (g.alpha_mode) {
        case core::GltfAlphaMode::Opaque: m.opacity = 1; break;
        case core::GltfAlphaMode::Blend: m.opacity = g.base_color.w; break;
        case core::GltfAlphaMode::Mask:
            // With a texture the cut is baked into its alpha; without, the factor alone decides.
            m.opacity = g.base_color_texture.is_present() ? 1.0f : (g.base_color.w >= g.alpha_cutoff ? 1.0f : 0.0f);
            break;
    }
    if (g.base_color_texture.is_present())
        m.base_color_texture = add_image(asset, g.base_color_texture.image, true, &g, textures);
    if (g.metallic_roughness_texture.is_present())
        m.metallic_roughness_texture = add_image(asset, g.metallic_roughness_texture.image, false, nullptr, textures);
    if (g.emissive_texture.is_present())
        m.emission_texture = add_image(asset, g.emissive_texture.image, true, nullptr, textures);
    return m;
}

}  // namespace

std::vector<MaterialDesc> brush_materials(const stamps::Brush& brush, TextureCache& textures,
                                          const MaterialDesc& fallback) {
    std::vector<MaterialDesc> out;
    if (const auto* gltf = dynamic_cast<const stamps::GltfBrush*>(&brush)) {
        const core::GltfAsset& asset = gltf->asset();
        for (size_t i = 0; i < asset.materials.size(); ++i) out.push_back(gltf_material(asset, i, textures));
    }
    out.push_back(fallback);
    return out;
}

PrototypeDesc brush_prototype(const core::Mesh& mesh, int fallback_material, const std::string& name) {
    PrototypeDesc proto;
    proto.name = name;
    std::vector<core::MeshPart> parts = mesh.parts;
    if (parts.empty()) parts.push_back(core::MeshPart{0, uint32_t(mesh.triangles.size()), -1});
    const size_t n = mesh.positions.size();
    std::vector<uint32_t> remap(n, kNoId);
    for (const core::MeshPart& part : parts) {
        if (part.triangle_count == 0) continue;
        if (size_t(part.first_triangle) + part.triangle_count > mesh.triangles.size())
            throw Error(name, "mesh part covers triangles past the " + std::to_string(mesh.triangles.size()) + " there are");
        MeshDesc m;
        m.name = name;
        m.material = part.material >= 0 && part.material < fallback_material ? part.material : fallback_material;
        std::fill(remap.begin(), remap.end(), kNoId);
        for (uint32_t t = part.first_triangle; t < part.first_triangle + part.triangle_count; ++t) {
            glm::uvec3 tri;
            for (int k = 0; k < 3; ++k) {
                const uint32_t v = mesh.triangles[t][k];
                if (v >= n) throw Error(name, "triangle " + std::to_string(t) + " uses vertex " + std::to_string(v));
                if (remap[v] == kNoId) {
                    remap[v] = uint32_t(m.positions.size());
                    m.positions.push_back(mesh.positions[v]);
                    if (!mesh.normals.empty()) m.normals.push_back(mesh.normals[v]);
                    if (!mesh.uvs.empty()) m.uvs.push_back(mesh.uvs[v]);
                }
                tri[k] = remap[v];
            }
            m.triangles.push_back(tri);
        }
        // Zero normals (vertices on degenerate faces only) are replaced by any unit vector.
        for (glm::vec3& nrm : m.normals)
            if (!(glm::dot(nrm, nrm) > 0)) nrm = glm::vec3(0, 0, 1);
        proto.meshes.push_back(std::move(m));
    }
    return proto;
}

}  // namespace mstamp::render
