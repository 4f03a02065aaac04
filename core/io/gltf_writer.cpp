// Writing a GltfAsset as binary glTF through tinygltf's writer (images as embedded PNG).
#include <stb_image_write.h>
#include <tiny_gltf.h>

#include <cstring>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/io/gltf_asset.h"

namespace mstamp::core {

namespace {

namespace tg = tinygltf;

/// Builds the tinygltf model, appending every array to one binary buffer.
class ModelBuilder {
  public:
    explicit ModelBuilder(const GltfAsset& asset) : a(asset) {
        m.asset.version = "2.0";
        m.asset.generator = "mstamp";
        m.buffers.emplace_back();
    }

    tg::Model build();

  private:
    /// Appends raw bytes as a new bufferView (4-byte aligned) and returns its index.
    int add_view(const void* data, size_t bytes, int target) {
        std::vector<unsigned char>& buf = m.buffers[0].data;
        while (buf.size() % 4) buf.push_back(0);
        tg::BufferView view;
        view.buffer = 0;
        view.byteOffset = buf.size();
        view.byteLength = bytes;
        view.target = target;
        const auto* p = static_cast<const unsigned char*>(data);
        buf.insert(buf.end(), p, p + bytes);
        m.bufferViews.push_back(view);
        return int(m.bufferViews.size() - 1);
    }

    /// A float accessor of `count` elements with `nc` components; min/max when `bounds`.
    int add_floats(const float* data, size_t count, int nc, int type, int target, bool bounds) {
        tg::Accessor acc;
        acc.bufferView = add_view(data, count * nc * sizeof(float), target);
        acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        acc.count = count;
        acc.type = type;
        if (bounds && count > 0) {
            acc.minValues.assign(nc, 0.0);
            acc.maxValues.assign(nc, 0.0);
            for (int c = 0; c < nc; ++c) {
                acc.minValues[c] = acc.maxValues[c] = data[c];
                for (size_t i = 1; i < count; ++i) {
                    acc.minValues[c] = std::min(acc.minValues[c], double(data[i * nc + c]));
                    acc.maxValues[c] = std::max(acc.maxValues[c], double(data[i * nc + c]));
                }
            }
        }
        m.accessors.push_back(acc);
        return int(m.accessors.size() - 1);
    }

    template <typename Vec>
    int add_vectors(const std::vector<Vec>& v, int type, int target = 0, bool bounds = false) {
        return add_floats(reinterpret_cast<const float*>(v.data()), v.size(), Vec::length(), type,
                          target, bounds);
    }

    int add_indices(const std::vector<glm::uvec3>& triangles) {
        tg::Accessor acc;
        acc.bufferView = add_view(triangles.data(), triangles.size() * sizeof(glm::uvec3),
                                  TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
        acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        acc.count = triangles.size() * 3;
        acc.type = TINYGLTF_TYPE_SCALAR;
        m.accessors.push_back(acc);
        return int(m.accessors.size() - 1);
    }

    int add_joints(const std::vector<glm::u16vec4>& joints) {
        tg::Accessor acc;
        acc.bufferView = add_view(joints.data(), joints.size() * sizeof(glm::u16vec4),
                                  TINYGLTF_TARGET_ARRAY_BUFFER);
        acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
        acc.count = joints.size();
        acc.type = TINYGLTF_TYPE_VEC4;
        m.accessors.push_back(acc);
        return int(m.accessors.size() - 1);
    }

    tg::TextureInfo texture_info(const GltfTextureRef& ref) const {
        tg::TextureInfo info;
        info.index = ref.image;  // one texture per image, in image order
        info.texCoord = ref.texcoord;
        return info;
    }

    const GltfAsset& a;
    tg::Model m;
};

void append_png(void* context, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(context);
    const auto* p = static_cast<const unsigned char*>(data);
    out->insert(out->end(), p, p + size);
}

tg::Value vec3_value(const glm::vec3& v) {
    return tg::Value(
        tg::Value::Array{tg::Value(double(v.x)), tg::Value(double(v.y)), tg::Value(double(v.z))});
}

tg::Model ModelBuilder::build() {
    for (const GltfNode& n : a.nodes) {
        tg::Node node;
        node.name = n.name;
        node.children = n.children;
        node.mesh = n.mesh;
        node.skin = n.skin;
        if (n.has_matrix) {
            for (int k = 0; k < 16; ++k) node.matrix.push_back(n.matrix[k / 4][k % 4]);
        } else {
            if (n.translation != glm::vec3(0.0f))
                node.translation = {n.translation.x, n.translation.y, n.translation.z};
            if (n.rotation != glm::quat(1.0f, 0.0f, 0.0f, 0.0f))
                node.rotation = {n.rotation.x, n.rotation.y, n.rotation.z, n.rotation.w};
            if (n.scale != glm::vec3(1.0f)) node.scale = {n.scale.x, n.scale.y, n.scale.z};
        }
        node.weights.assign(n.weights.begin(), n.weights.end());
        m.nodes.push_back(node);
    }
    for (const GltfMesh& gm : a.meshes) {
        tg::Mesh mesh;
        mesh.name = gm.name;
        if (std::any_of(gm.weights.begin(), gm.weights.end(), [](float w) { return w != 0.0f; }))
            mesh.weights.assign(gm.weights.begin(), gm.weights.end());
        for (const GltfPrimitive& p : gm.primitives) {
            tg::Primitive prim;
            prim.mode = TINYGLTF_MODE_TRIANGLES;
            prim.material = p.material;
            prim.attributes["POSITION"] =
                add_vectors(p.positions, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
            if (!p.normals.empty())
                prim.attributes["NORMAL"] =
                    add_vectors(p.normals, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
            if (!p.tangents.empty())
                prim.attributes["TANGENT"] =
                    add_vectors(p.tangents, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
            if (!p.uvs.empty())
                prim.attributes["TEXCOORD_0"] =
                    add_vectors(p.uvs, TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER);
            if (!p.colors.empty())
                prim.attributes["COLOR_0"] =
                    add_vectors(p.colors, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
            if (!p.joints.empty()) {
                prim.attributes["JOINTS_0"] = add_joints(p.joints);
                prim.attributes["WEIGHTS_0"] =
                    add_vectors(p.weights, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
            }
            prim.indices = add_indices(p.triangles);
            for (const GltfMorphTarget& t : p.targets) {
                std::map<std::string, int> target;
                if (!t.positions.empty())
                    target["POSITION"] = add_vectors(t.positions, TINYGLTF_TYPE_VEC3,
                                                     TINYGLTF_TARGET_ARRAY_BUFFER, true);
                if (!t.normals.empty())
                    target["NORMAL"] =
                        add_vectors(t.normals, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
                if (!t.tangents.empty())
                    target["TANGENT"] =
                        add_vectors(t.tangents, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
                prim.targets.push_back(target);
            }
            mesh.primitives.push_back(prim);
        }
        if (!gm.target_names.empty()) {
            tg::Value::Array names;
            for (const std::string& s : gm.target_names) names.emplace_back(s);
            mesh.extras = tg::Value(tg::Value::Object{{"targetNames", tg::Value(names)}});
        }
        m.meshes.push_back(mesh);
    }
    for (const GltfSkin& s : a.skins) {
        tg::Skin skin;
        skin.name = s.name;
        skin.joints = s.joints;
        skin.skeleton = s.skeleton;
        skin.inverseBindMatrices =
            add_floats(reinterpret_cast<const float*>(s.inverse_bind_matrices.data()),
                       s.inverse_bind_matrices.size(), 16, TINYGLTF_TYPE_MAT4, 0, false);
        m.skins.push_back(skin);
    }
    for (const GltfAnimation& ga : a.animations) {
        tg::Animation anim;
        anim.name = ga.name;
        for (const GltfSampler& s : ga.samplers) {
            tg::AnimationSampler as;
            as.interpolation = s.interpolation == GltfInterpolation::Linear ? "LINEAR"
                               : s.interpolation == GltfInterpolation::Step ? "STEP"
                                                                            : "CUBICSPLINE";
            as.input = add_floats(s.times.data(), s.times.size(), 1, TINYGLTF_TYPE_SCALAR, 0, true);
            const int type = s.components == 3   ? TINYGLTF_TYPE_VEC3
                             : s.components == 4 ? TINYGLTF_TYPE_VEC4
                                                 : TINYGLTF_TYPE_SCALAR;
            const int nc = type == TINYGLTF_TYPE_SCALAR ? 1 : s.components;
            as.output = add_floats(s.values.data(), s.values.size() / nc, nc, type, 0, false);
            anim.samplers.push_back(as);
        }
        for (const GltfChannel& c : ga.channels) {
            tg::AnimationChannel ch;
            ch.sampler = c.sampler;
            ch.target_node = c.node;
            ch.target_path = c.path == GltfPath::Translation ? "translation"
                             : c.path == GltfPath::Rotation  ? "rotation"
                             : c.path == GltfPath::Scale     ? "scale"
                                                             : "weights";
            anim.channels.push_back(ch);
        }
        m.animations.push_back(anim);
    }
    for (const GltfMaterial& gm : a.materials) {
        tg::Material mat;
        mat.name = gm.name;
        mat.pbrMetallicRoughness.baseColorFactor = {gm.base_color.r, gm.base_color.g,
                                                    gm.base_color.b, gm.base_color.a};
        mat.pbrMetallicRoughness.metallicFactor = gm.metallic;
        mat.pbrMetallicRoughness.roughnessFactor = gm.roughness;
        if (gm.base_color_texture.is_present())
            mat.pbrMetallicRoughness.baseColorTexture = texture_info(gm.base_color_texture);
        if (gm.metallic_roughness_texture.is_present())
            mat.pbrMetallicRoughness.metallicRoughnessTexture =
                texture_info(gm.metallic_roughness_texture);
        if (gm.normal_texture.is_present()) {
            mat.normalTexture.index = gm.normal_texture.image;
            mat.normalTexture.texCoord = gm.normal_texture.texcoord;
            mat.normalTexture.scale = gm.normal_texture.scale;
        }
        if (gm.emissive_texture.is_present())
            mat.emissiveTexture = texture_info(gm.emissive_texture);
        mat.emissiveFactor = {gm.emissive.r, gm.emissive.g, gm.emissive.b};
        mat.alphaMode = gm.alpha_mode == GltfAlphaMode::Opaque ? "OPAQUE"
                        : gm.alpha_mode == GltfAlphaMode::Mask ? "MASK"
                                                               : "BLEND";
        mat.alphaCutoff = gm.alpha_cutoff;
        mat.doubleSided = gm.is_double_sided;
        m.materials.push_back(mat);
    }
    for (size_t i = 0; i < a.images.size(); ++i) {
        const GltfImage& gi = a.images[i];
        std::vector<unsigned char> png;
        if (!stbi_write_png_to_func(append_png, &png, gi.width, gi.height, 4, gi.rgba.data(),
                                    gi.width * 4))
            throw Error(a.path, "image " + std::to_string(i) + ": PNG encoding failed");
        tg::Image image;
        image.name = gi.name;
        image.mimeType = "image/png";
        image.bufferView = add_view(png.data(), png.size(), 0);
        m.images.push_back(image);
        tg::Texture tex;
        tex.source = int(i);
        m.textures.push_back(tex);
    }
    tg::Scene scene;
    scene.nodes = a.roots;
    tg::Value::Object extras;
    if (a.forward) extras["forward"] = vec3_value(*a.forward);
    if (a.up) extras["up"] = vec3_value(*a.up);
    if (a.pivot) extras["pivot"] = vec3_value(*a.pivot);
    if (!extras.empty()) scene.extras = tg::Value(extras);
    m.scenes.push_back(scene);
    m.defaultScene = 0;
    while (m.buffers[0].data.size() % 4) m.buffers[0].data.push_back(0);
    return m;
}

}  // namespace

std::string encode_glb(const GltfAsset& asset) {
    validate(asset);
    tg::Model model = ModelBuilder(asset).build();
    tg::TinyGLTF writer;
    std::ostringstream out;
    if (!writer.WriteGltfSceneToStream(&model, out, false, true))
        throw Error(asset.path, "tinygltf could not encode the asset");
    return out.str();
}

void write_glb(const std::string& path, const GltfAsset& asset) {
    const std::string bytes = encode_glb(asset);
    write_file_atomically(
        path, [&](std::ostream& out) { out.write(bytes.data(), std::streamsize(bytes.size())); });
}

}  // namespace mstamp::core
