// Reading .gltf/.glb files through tinygltf into the parser-free GltfAsset model.
// This is the one translation unit that compiles tinygltf's (and stb's) implementation.
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/io/gltf_asset.h"

namespace mstamp::core {

namespace {

namespace tg = tinygltf;

// Beyond this many elements an accessor is refused: a corrupt count must not become an
// allocation of terabytes.
constexpr size_t kMaxAccessorCount = size_t(1) << 26;

/// Decodes every image to 8-bit RGBA, whatever its stored channel count or depth.
bool decode_image(tg::Image* image, const int index, std::string* err, std::string*, int, int,
                  const unsigned char* bytes, int size, void*) {
    // tinygltf hands an image in a buffer view over without checking the view against its
    // buffer (a corrupt file made it read freed memory, found by the gltf fuzzer): such images
    // are decoded after loading, from the checked view (decode_buffer_view_images).
    if (image->bufferView >= 0) return true;
    int w = 0, h = 0, comp = 0;
    unsigned char* data = stbi_load_from_memory(bytes, size, &w, &h, &comp, 4);
    if (!data) {
        if (err)
            *err += "image " + std::to_string(index) + ": cannot decode (" +
                    (stbi_failure_reason() ? stbi_failure_reason() : "unknown format") + ")\n";
        return false;
    }
    image->width = w;
    image->height = h;
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image.assign(data, data + size_t(w) * size_t(h) * 4);
    stbi_image_free(data);
    return true;
}

// Decodes the images decode_image left for later, each from its buffer view once the view is
// known to lie inside its buffer.
void decode_buffer_view_images(tg::Model& model, const std::string& path) {
    for (size_t i = 0; i < model.images.size(); ++i) {
        tg::Image& image = model.images[i];
        if (image.bufferView < 0) continue;
        const std::string what = "image " + std::to_string(i);
        if (size_t(image.bufferView) >= model.bufferViews.size())
            throw Error(path, what + ": bufferView " + std::to_string(image.bufferView) + " does not exist");
        const tg::BufferView& view = model.bufferViews[size_t(image.bufferView)];
        if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
            throw Error(path, what + ": buffer " + std::to_string(view.buffer) + " does not exist");
        const std::vector<unsigned char>& data = model.buffers[size_t(view.buffer)].data;
        if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset ||
            view.byteLength > size_t(std::numeric_limits<int>::max()))
            throw Error(path, what + ": bufferView " + std::to_string(image.bufferView) +
                                  " lies outside its buffer of " + std::to_string(data.size()) + " bytes");
        std::string err;
        const int buffer_view = image.bufferView;
        image.bufferView = -1;  // decode_image decodes it now
        if (!decode_image(&image, int(i), &err, nullptr, 0, 0, data.data() + view.byteOffset,
                          int(view.byteLength), nullptr))
            throw Error(path, "cannot parse glTF: " + err.substr(0, err.size() - 1));
        image.bufferView = buffer_view;
    }
}

int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        case TINYGLTF_TYPE_MAT2:
            return 4;
        case TINYGLTF_TYPE_MAT3:
            return 9;
        case TINYGLTF_TYPE_MAT4:
            return 16;
    }
    return 0;
}

int component_size(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
    }
    return 0;
}

/// One raw component as a double, normalised to [0,1]/[-1,1] when `normalized` (glTF §3.11).
double component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t v;
            std::memcpy(&v, p, 1);
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? *p / 255.0 : *p;
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v;
            std::memcpy(&v, p, 4);
            return v;
        }
    }
    return 0.0;
}

/// Converts one tinygltf model, checking every index and byte range before touching data.
class Converter {
  public:
    Converter(const tg::Model& model, std::string path) : m(model), m_path(std::move(path)) {}

    GltfAsset convert();

  private:
    [[noreturn]] void fail(const std::string& what) const { throw Error(m_path, what); }

    /// A byte range of a buffer view, checked against the view and its buffer.
    const unsigned char* view_bytes(int view, size_t offset, size_t stride, size_t count,
                                    size_t element, const std::string& what) const {
        if (view < 0 || view >= int(m.bufferViews.size()))
            fail(what + ": bufferView " + std::to_string(view) + " is out of range (" +
                 std::to_string(m.bufferViews.size()) + " bufferViews)");
        const tg::BufferView& bv = m.bufferViews[view];
        if (bv.buffer < 0 || bv.buffer >= int(m.buffers.size()))
            fail(what + ": bufferView " + std::to_string(view) + " names missing buffer " +
                 std::to_string(bv.buffer));
        const tg::Buffer& buf = m.buffers[bv.buffer];
        if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
            fail(what + ": bufferView " + std::to_string(view) + " (bytes " +
                 std::to_string(bv.byteOffset) + "+" + std::to_string(bv.byteLength) +
                 ") exceeds buffer " + std::to_string(bv.buffer) + " of " +
                 std::to_string(buf.data.size()) + " bytes");
        if (count > 0) {
            const size_t end = offset + stride * (count - 1) + element;  // count is bounded
            if (offset > bv.byteLength || end > bv.byteLength)
                fail(what + " is out of range: needs " + std::to_string(end) +
                     " bytes of bufferView " + std::to_string(view) + ", which has " +
                     std::to_string(bv.byteLength));
        }
        return buf.data.data() + bv.byteOffset;
    }

    /// Every component of accessor `index` as doubles, `count × components` of them, with
    /// sparse substitution applied. `what` names the use in errors.
    std::vector<double> read(int index, const std::string& what, int* components_out = nullptr,
                             size_t* count_out = nullptr) const {
        if (index < 0 || index >= int(m.accessors.size()))
            fail(what + ": accessor " + std::to_string(index) + " is out of range (" +
                 std::to_string(m.accessors.size()) + " accessors)");
        const tg::Accessor& a = m.accessors[index];
        const std::string aw = what + " (accessor " + std::to_string(index) + ")";
        const int nc = component_count(a.type);
        const int cs = component_size(a.componentType);
        if (nc == 0 || cs == 0) fail(aw + ": unknown type or component type");
        if ((a.type == TINYGLTF_TYPE_MAT2 || a.type == TINYGLTF_TYPE_MAT3) && cs < 4)
            fail(aw + ": padded 8/16-bit matrices are not supported");
        if (a.count > kMaxAccessorCount)
            fail(aw + ": count " + std::to_string(a.count) + " is too large");
        const size_t element = size_t(nc) * size_t(cs);
        std::vector<double> out(a.count * size_t(nc), 0.0);
        if (a.bufferView >= 0) {
            size_t stride = element;
            const tg::BufferView* bv =
                a.bufferView < int(m.bufferViews.size()) ? &m.bufferViews[a.bufferView] : nullptr;
            if (bv && bv->byteStride != 0) {
                if (bv->byteStride > 252)
                    fail(aw + ": byteStride " + std::to_string(bv->byteStride) + " exceeds 252");
                if (bv->byteStride < element)
                    fail(aw + ": byteStride " + std::to_string(bv->byteStride) +
                         " is smaller than the element size " + std::to_string(element));
                stride = bv->byteStride;
            }
            const unsigned char* base =
                view_bytes(a.bufferView, a.byteOffset, stride, a.count, element, aw);
            for (size_t i = 0; i < a.count; ++i)
                for (int c = 0; c < nc; ++c)
                    out[i * nc + c] = component(base + a.byteOffset + i * stride + size_t(c) * cs,
                                                a.componentType, a.normalized);
        }
        if (a.sparse.isSparse) {
            const size_t sc = size_t(std::max(a.sparse.count, 0));
            if (a.sparse.count < 0 || sc > a.count)
                fail(aw + ": sparse count exceeds the accessor count");
            const int ict = a.sparse.indices.componentType;
            const int ics = component_size(ict);
            if (ics == 0 || ict == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                ict == TINYGLTF_COMPONENT_TYPE_BYTE || ict == TINYGLTF_COMPONENT_TYPE_SHORT)
                fail(aw + ": sparse indices must be unsigned integers");
            if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
                fail(aw + ": negative sparse byteOffset");
            const unsigned char* ib =
                view_bytes(a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset),
                           size_t(ics), sc, size_t(ics), aw + " sparse indices");
            const unsigned char* vb =
                view_bytes(a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset), element,
                           sc, element, aw + " sparse values");
            for (size_t k = 0; k < sc; ++k) {
                const size_t target =
                    size_t(component(ib + a.sparse.indices.byteOffset + k * ics, ict, false));
                if (target >= a.count)
                    fail(aw + ": sparse index " + std::to_string(target) + " is out of range");
                for (int c = 0; c < nc; ++c)
                    out[target * nc + c] =
                        component(vb + a.sparse.values.byteOffset + k * element + size_t(c) * cs,
                                  a.componentType, a.normalized);
            }
        }
        if (components_out) *components_out = nc;
        if (count_out) *count_out = a.count;
        return out;
    }

    /// An accessor whose elements must have exactly `nc` components.
    std::vector<double> read_exact(int index, int nc, const std::string& what) const {
        int got = 0;
        std::vector<double> v = read(index, what, &got);
        if (got != nc)
            fail(what + " (accessor " + std::to_string(index) + "): expected " +
                 std::to_string(nc) + " components per element, found " + std::to_string(got));
        return v;
    }

    template <typename Vec, int N>
    std::vector<Vec> read_vectors(int index, const std::string& what) const {
        const std::vector<double> v = read_exact(index, N, what);
        std::vector<Vec> out(v.size() / N);
        for (size_t i = 0; i < out.size(); ++i)
            for (int c = 0; c < N; ++c)
                out[i][c] = static_cast<typename Vec::value_type>(v[i * N + c]);
        return out;
    }

    GltfPrimitive convert_primitive(const tg::Primitive& p, const std::string& what) const;
    void convert_animation(const tg::Animation& a, size_t index, GltfAsset& out) const;
    GltfTextureRef texture(int texture, int texcoord, const std::string& what) const {
        GltfTextureRef ref;
        if (texture < 0) return ref;
        if (texture >= int(m.textures.size()))
            fail(what + ": texture " + std::to_string(texture) + " is out of range");
        ref.image = m.textures[texture].source;
        if (ref.image >= int(m.images.size()))
            fail(what + ": texture " + std::to_string(texture) + " names missing image " +
                 std::to_string(ref.image));
        ref.texcoord = texcoord;
        return ref;
    }

    const tg::Model& m;
    std::string m_path;
};

GltfPrimitive Converter::convert_primitive(const tg::Primitive& p, const std::string& what) const {
    GltfPrimitive out;
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN)
        fail(what + ": mode " + std::to_string(mode) +
             " is not a triangle mode (only triangles, strips and fans are supported)");
    auto attr = [&](const char* name) {
        auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    };
    if (attr("POSITION") < 0) fail(what + " has no POSITION attribute");
    if (attr("JOINTS_1") >= 0 || attr("WEIGHTS_1") >= 0)
        fail(what + ": more than four joint influences (JOINTS_1/WEIGHTS_1) are not supported");
    out.positions = read_vectors<glm::vec3, 3>(attr("POSITION"), what + " POSITION");
    const size_t n = out.positions.size();
    if (attr("NORMAL") >= 0)
        out.normals = read_vectors<glm::vec3, 3>(attr("NORMAL"), what + " NORMAL");
    if (attr("TANGENT") >= 0)
        out.tangents = read_vectors<glm::vec4, 4>(attr("TANGENT"), what + " TANGENT");
    if (attr("TEXCOORD_0") >= 0)
        out.uvs = read_vectors<glm::vec2, 2>(attr("TEXCOORD_0"), what + " TEXCOORD_0");
    if (attr("COLOR_0") >= 0) {
        int nc = 0;
        const std::vector<double> c = read(attr("COLOR_0"), what + " COLOR_0", &nc);
        if (nc != 3 && nc != 4) fail(what + " COLOR_0: expected VEC3 or VEC4");
        out.colors.resize(c.size() / nc);
        for (size_t i = 0; i < out.colors.size(); ++i)
            out.colors[i] = {float(c[i * nc]), float(c[i * nc + 1]), float(c[i * nc + 2]),
                             nc == 4 ? float(c[i * nc + 3]) : 1.0f};
    }
    if (attr("JOINTS_0") >= 0 || attr("WEIGHTS_0") >= 0) {
        if (attr("JOINTS_0") < 0 || attr("WEIGHTS_0") < 0)
            fail(what + ": JOINTS_0 and WEIGHTS_0 must come together");
        const std::vector<double> j = read_exact(attr("JOINTS_0"), 4, what + " JOINTS_0");
        out.weights = read_vectors<glm::vec4, 4>(attr("WEIGHTS_0"), what + " WEIGHTS_0");
        out.joints.resize(j.size() / 4);
        for (size_t i = 0; i < j.size(); ++i) {
            if (j[i] < 0 || j[i] >= double(kGltfMaxJoints))
                fail(what + " JOINTS_0: joint index " + std::to_string(int64_t(j[i])) +
                     " exceeds the " + std::to_string(kGltfMaxJoints) + " joints allowed");
            out.joints[i / 4][i % 4] = uint16_t(j[i]);
        }
        // Weights are normalised so that exporters' rounding does not shrink the mesh; a vertex
        // with no weight at all follows its first joint.
        for (glm::vec4& w : out.weights) {
            const float sum = w.x + w.y + w.z + w.w;
            w = sum > 0.0f ? w / sum : glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
        }
    }
    if (p.indices >= 0) {
        int nc = 0;
        const std::vector<double> idx = read(p.indices, what + " indices", &nc);
        const tg::Accessor& a = m.accessors[p.indices];
        if (nc != 1 || a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
            a.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
            a.componentType == TINYGLTF_COMPONENT_TYPE_SHORT)
            fail(what + " indices: must be unsigned integer scalars");
        std::vector<uint32_t> list(idx.begin(), idx.end());
        for (uint32_t i : list)
            if (i >= n)
                fail(what + " indices: index " + std::to_string(i) + " is out of range (" +
                     std::to_string(n) + " vertices)");
        auto tri = [&](size_t a0, size_t a1, size_t a2) {
            out.triangles.push_back({list[a0], list[a1], list[a2]});
        };
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (list.size() % 3)
                fail(what + ": index count " + std::to_string(list.size()) +
                     " is not a multiple of 3");
            for (size_t i = 0; i + 2 < list.size(); i += 3) tri(i, i + 1, i + 2);
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (size_t i = 0; i + 2 < list.size(); ++i)
                i % 2 ? tri(i + 1, i, i + 2) : tri(i, i + 1, i + 2);
        } else {
            for (size_t i = 1; i + 1 < list.size(); ++i) tri(0, i, i + 1);
        }
    } else {
        const uint32_t nv = uint32_t(n);
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (nv % 3)
                fail(what + ": vertex count " + std::to_string(nv) + " is not a multiple of 3");
            for (uint32_t i = 0; i + 2 < nv; i += 3) out.triangles.push_back({i, i + 1, i + 2});
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (uint32_t i = 0; i + 2 < nv; ++i)
                out.triangles.push_back(i % 2 ? glm::uvec3(i + 1, i, i + 2)
                                              : glm::uvec3(i, i + 1, i + 2));
        } else {
            for (uint32_t i = 1; i + 1 < nv; ++i) out.triangles.push_back({0, i, i + 1});
        }
    }
    for (size_t t = 0; t < p.targets.size(); ++t) {
        GltfMorphTarget target;
        const std::string tw = what + " morph target " + std::to_string(t);
        for (const auto& [name, accessor] : p.targets[t]) {
            if (name == "POSITION")
                target.positions = read_vectors<glm::vec3, 3>(accessor, tw + " POSITION");
            else if (name == "NORMAL")
                target.normals = read_vectors<glm::vec3, 3>(accessor, tw + " NORMAL");
            else if (name == "TANGENT")
                target.tangents = read_vectors<glm::vec3, 3>(accessor, tw + " TANGENT");
        }
        out.targets.push_back(std::move(target));
    }
    out.material = p.material;
    return out;
}

void Converter::convert_animation(const tg::Animation& a, size_t index, GltfAsset& out) const {
    GltfAnimation anim;
    anim.name = a.name.empty() ? "animation_" + std::to_string(index) : a.name;
    const std::string what = "animation " + std::to_string(index) + " '" + anim.name + "'";
    for (size_t s = 0; s < a.samplers.size(); ++s) {
        const tg::AnimationSampler& as = a.samplers[s];
        const std::string sw = what + " sampler " + std::to_string(s);
        GltfSampler sampler;
        if (as.interpolation.empty() || as.interpolation == "LINEAR")
            sampler.interpolation = GltfInterpolation::Linear;
        else if (as.interpolation == "STEP")
            sampler.interpolation = GltfInterpolation::Step;
        else if (as.interpolation == "CUBICSPLINE")
            sampler.interpolation = GltfInterpolation::CubicSpline;
        else
            fail(sw + ": unknown interpolation '" + as.interpolation + "'");
        const std::vector<double> t = read_exact(as.input, 1, sw + " input");
        sampler.times.assign(t.begin(), t.end());
        int nc = 0;
        size_t count = 0;
        const std::vector<double> v = read(as.output, sw + " output", &nc, &count);
        sampler.values.assign(v.begin(), v.end());
        const size_t groups = sampler.times.size() *
                              (sampler.interpolation == GltfInterpolation::CubicSpline ? 3 : 1);
        if (groups == 0 || v.size() % groups != 0)
            fail(sw + ": " + std::to_string(count) + " output elements do not match " +
                 std::to_string(sampler.times.size()) + " keyframes");
        sampler.components = int(v.size() / groups);
        anim.samplers.push_back(std::move(sampler));
    }
    for (size_t c = 0; c < a.channels.size(); ++c) {
        const tg::AnimationChannel& ac = a.channels[c];
        const std::string cw = what + " channel " + std::to_string(c);
        GltfChannel ch;
        ch.sampler = ac.sampler;
        ch.node = ac.target_node;
        if (ac.target_path == "translation")
            ch.path = GltfPath::Translation;
        else if (ac.target_path == "rotation")
            ch.path = GltfPath::Rotation;
        else if (ac.target_path == "scale")
            ch.path = GltfPath::Scale;
        else if (ac.target_path == "weights")
            ch.path = GltfPath::Weights;
        else
            fail(cw + ": unknown target path '" + ac.target_path + "'");
        if (ch.sampler < 0 || ch.sampler >= int(anim.samplers.size()))
            fail(cw + ": sampler " + std::to_string(ch.sampler) + " is out of range");
        if (anim.samplers[ch.sampler].times.empty()) fail(cw + ": its sampler has no keyframes");
        anim.duration = std::max(anim.duration, anim.samplers[ch.sampler].times.back());
        anim.channels.push_back(ch);
    }
    out.animations.push_back(std::move(anim));
}

std::optional<glm::vec3> extras_vec3(const tg::Value& extras, const char* key) {
    if (!extras.IsObject() || !extras.Has(key)) return std::nullopt;
    const tg::Value& v = extras.Get(key);
    if (!v.IsArray() || v.ArrayLen() != 3) return std::nullopt;
    glm::vec3 out;
    for (int i = 0; i < 3; ++i) {
        if (!v.Get(i).IsNumber()) return std::nullopt;
        out[i] = float(v.Get(i).GetNumberAsDouble());
    }
    return out;
}

GltfAsset Converter::convert() {
    GltfAsset out;
    out.path = m_path;
    for (size_t i = 0; i < m.nodes.size(); ++i) {
        const tg::Node& n = m.nodes[i];
        const std::string what = "node " + std::to_string(i);
        GltfNode node;
        node.name = n.name;
        node.children = n.children;
        node.mesh = n.mesh;
        node.skin = n.skin;
        if (n.matrix.size() == 16) {
            node.has_matrix = true;
            for (int k = 0; k < 16; ++k)
                node.matrix[k / 4][k % 4] = float(n.matrix[k]);  // column-major
        } else if (!n.matrix.empty()) {
            fail(what + ": matrix must have 16 numbers");
        }
        if (n.translation.size() == 3)
            node.translation = {float(n.translation[0]), float(n.translation[1]),
                                float(n.translation[2])};
        else if (!n.translation.empty())
            fail(what + ": translation must have 3 numbers");
        if (n.scale.size() == 3)
            node.scale = {float(n.scale[0]), float(n.scale[1]), float(n.scale[2])};
        else if (!n.scale.empty())
            fail(what + ": scale must have 3 numbers");
        if (n.rotation.size() == 4) {
            const glm::quat q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]),
                              float(n.rotation[2]));
            const float len = glm::length(q);
            if (!(len > 0.0f) || !std::isfinite(len))
                fail(what + ": rotation is not a unit quaternion");
            node.rotation = q / len;
        } else if (!n.rotation.empty()) {
            fail(what + ": rotation must have 4 numbers");
        }
        node.weights.assign(n.weights.begin(), n.weights.end());
        out.nodes.push_back(std::move(node));
    }
    for (size_t i = 0; i < m.meshes.size(); ++i) {
        const tg::Mesh& tm = m.meshes[i];
        GltfMesh mesh;
        mesh.name = tm.name;
        mesh.weights.assign(tm.weights.begin(), tm.weights.end());
        for (size_t p = 0; p < tm.primitives.size(); ++p)
            mesh.primitives.push_back(convert_primitive(
                tm.primitives[p], "mesh " + std::to_string(i) + " primitive " + std::to_string(p)));
        if (mesh.weights.empty()) mesh.weights.assign(mesh.target_count(), 0.0f);
        if (tm.extras.IsObject() && tm.extras.Has("targetNames")) {
            const tg::Value& names = tm.extras.Get("targetNames");
            if (names.IsArray())
                for (size_t k = 0; k < names.ArrayLen(); ++k)
                    mesh.target_names.push_back(
                        names.Get(int(k)).IsString() ? names.Get(int(k)).Get<std::string>() : "");
        }
        out.meshes.push_back(std::move(mesh));
    }
    for (size_t i = 0; i < m.skins.size(); ++i) {
        const tg::Skin& ts = m.skins[i];
        GltfSkin skin;
        skin.name = ts.name;
        skin.joints = ts.joints;
        skin.skeleton = ts.skeleton;
        if (skin.joints.size() > kGltfMaxJoints)
            fail("skin " + std::to_string(i) + " has " + std::to_string(skin.joints.size()) +
                 " joints, more than the " + std::to_string(kGltfMaxJoints) + " allowed");
        if (ts.inverseBindMatrices >= 0) {
            const std::vector<double> v = read_exact(
                ts.inverseBindMatrices, 16, "skin " + std::to_string(i) + " inverseBindMatrices");
            for (size_t k = 0; k + 15 < v.size(); k += 16) {
                glm::mat4 mat;
                for (int e = 0; e < 16; ++e) mat[e / 4][e % 4] = float(v[k + e]);
                skin.inverse_bind_matrices.push_back(mat);
            }
        } else {
            skin.inverse_bind_matrices.assign(skin.joints.size(), glm::mat4(1.0f));
        }
        out.skins.push_back(std::move(skin));
    }
    for (size_t i = 0; i < m.animations.size(); ++i) convert_animation(m.animations[i], i, out);
    for (size_t i = 0; i < m.materials.size(); ++i) {
        const tg::Material& tm = m.materials[i];
        const std::string what = "material " + std::to_string(i);
        GltfMaterial mat;
        mat.name = tm.name;
        const auto& pbr = tm.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() == 4)
            mat.base_color = {float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
                              float(pbr.baseColorFactor[2]), float(pbr.baseColorFactor[3])};
        mat.metallic = float(pbr.metallicFactor);
        mat.roughness = float(pbr.roughnessFactor);
        if (tm.emissiveFactor.size() == 3)
            mat.emissive = {float(tm.emissiveFactor[0]), float(tm.emissiveFactor[1]),
                            float(tm.emissiveFactor[2])};
        mat.base_color_texture =
            texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, what);
        mat.metallic_roughness_texture = texture(pbr.metallicRoughnessTexture.index,
                                                 pbr.metallicRoughnessTexture.texCoord, what);
        mat.normal_texture = texture(tm.normalTexture.index, tm.normalTexture.texCoord, what);
        mat.normal_texture.scale = float(tm.normalTexture.scale);
        mat.emissive_texture = texture(tm.emissiveTexture.index, tm.emissiveTexture.texCoord, what);
        if (tm.alphaMode == "OPAQUE")
            mat.alpha_mode = GltfAlphaMode::Opaque;
        else if (tm.alphaMode == "MASK")
            mat.alpha_mode = GltfAlphaMode::Mask;
        else if (tm.alphaMode == "BLEND")
            mat.alpha_mode = GltfAlphaMode::Blend;
        else
            fail(what + ": unknown alphaMode '" + tm.alphaMode + "'");
        mat.alpha_cutoff = float(tm.alphaCutoff);
        mat.is_double_sided = tm.doubleSided;
        out.materials.push_back(std::move(mat));
    }
    for (size_t i = 0; i < m.images.size(); ++i) {
        const tg::Image& ti = m.images[i];
        if (ti.image.empty() || ti.width <= 0 || ti.height <= 0)
            fail("image " + std::to_string(i) + (ti.uri.empty() ? "" : " '" + ti.uri + "'") +
                 ": cannot be loaded");
        GltfImage image;
        image.name = ti.name;
        image.width = ti.width;
        image.height = ti.height;
        image.rgba = ti.image;
        out.images.push_back(std::move(image));
    }
    const int scene = m.defaultScene >= 0 ? m.defaultScene : (m.scenes.empty() ? -1 : 0);
    if (scene >= int(m.scenes.size()))
        fail("default scene " + std::to_string(scene) + " is out of range");
    if (scene >= 0) {
        out.roots = m.scenes[scene].nodes;
        out.forward = extras_vec3(m.scenes[scene].extras, "forward");
        out.up = extras_vec3(m.scenes[scene].extras, "up");
        out.pivot = extras_vec3(m.scenes[scene].extras, "pivot");
    }
    finalize_hierarchy(out);
    validate(out);
    return out;
}

std::string trim(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    for (char& c : s)
        if (c == '\n') c = ';';
    return s;
}

}  // namespace

GltfAsset parse_gltf(const std::string& bytes, const std::string& path) {
    tg::TinyGLTF loader;
    loader.SetImageLoader(decode_image, nullptr);
    tg::Model model;
    std::string err, warn;
    const std::string base = std::filesystem::path(path).parent_path().string();
    const bool is_binary = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
        throw Error(path, "file is too large");
    bool ok = false;
    if (is_binary)
        ok = loader.LoadBinaryFromMemory(&model, &err, &warn,
                                         reinterpret_cast<const unsigned char*>(bytes.data()),
                                         static_cast<unsigned int>(bytes.size()), base);
    else
        ok = loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                        static_cast<unsigned int>(bytes.size()), base);
    if (!ok || !err.empty())
        throw Error(
            path, "cannot parse glTF: " + (err.empty() ? std::string("unknown error") : trim(err)));
    decode_buffer_view_images(model, path);
    return Converter(model, path).convert();
}

GltfAsset load_gltf(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw Error(path, "no such file");
    return parse_gltf(read_file(path), path);
}

}  // namespace mstamp::core
