// Geometry, rigs, clips and textures of the shipped fish, butterfly and bird brushes.
#include "tools/brush_models.h"

#include <cmath>
#include <functional>
#include <glm/geometric.hpp>

#include "core/frame.h"
#include "core/io/gltf_pose.h"
#include "core/mesh.h"

namespace mstamp::tools {

namespace {

using core::GltfAnimation;
using core::GltfAsset;
using core::GltfChannel;
using core::GltfInterpolation;
using core::GltfNode;
using core::GltfPath;
using core::GltfPrimitive;
using core::GltfSampler;

constexpr float kPi = 3.14159265358979f;

float deg(float d) { return d * kPi / 180.0f; }
/// sin(x) clamped at 0, so that fractional powers of it stay real at the ends of a profile.
float positive_sin(float x) { return std::max(0.0f, std::sin(x)); }
float smoothstep(float t) { return t * t * (3.0f - 2.0f * t); }

/// Rotation by `angle` radians about a unit `axis`.
glm::quat axis_angle(const glm::vec3& axis, float angle) {
    const float s = std::sin(0.5f * angle);
    return glm::quat(std::cos(0.5f * angle), axis.x * s, axis.y * s, axis.z * s);
}

/// Times i·duration/(n−1), i = 0..n−1.
std::vector<float> key_times(float duration, int n) {
    std::vector<float> t;
    for (int i = 0; i < n; ++i) t.push_back(duration * float(i) / float(n - 1));
    return t;
}

void add_channel(GltfAnimation& anim, int node, GltfPath path, GltfSampler sampler) {
    anim.samplers.push_back(std::move(sampler));
    anim.channels.push_back(GltfChannel{int(anim.samplers.size() - 1), node, path});
    anim.duration = std::max(anim.duration, anim.samplers.back().times.back());
}

/// A LINEAR rotation channel sampled from `rotation(t)` at `times`.
void add_rotation(GltfAnimation& anim, int node, const std::vector<float>& times,
                  const std::function<glm::quat(float)>& rotation) {
    GltfSampler s;
    s.components = 4;
    s.times = times;
    for (float t : times) {
        const glm::quat q = rotation(t);
        s.values.insert(s.values.end(), {q.x, q.y, q.z, q.w});
    }
    add_channel(anim, node, GltfPath::Rotation, std::move(s));
}

/// A LINEAR translation or scale channel sampled from `value(t)` at `times`.
void add_vec3(GltfAnimation& anim, int node, GltfPath path, const std::vector<float>& times,
              const std::function<glm::vec3(float)>& value) {
    GltfSampler s;
    s.components = 3;
    s.times = times;
    for (float t : times) {
        const glm::vec3 v = value(t);
        s.values.insert(s.values.end(), {v.x, v.y, v.z});
    }
    add_channel(anim, node, path, std::move(s));
}

/// A CUBICSPLINE channel from values and their time derivatives at `times` (tangents are
/// derivatives: the sampler scales them by the keyframe interval).
void add_cubic(GltfAnimation& anim, int node, GltfPath path, const std::vector<float>& times,
               const std::vector<std::vector<float>>& values,
               const std::vector<std::vector<float>>& slopes) {
    GltfSampler s;
    s.interpolation = GltfInterpolation::CubicSpline;
    s.components = int(values.front().size());
    s.times = times;
    for (size_t k = 0; k < times.size(); ++k) {
        s.values.insert(s.values.end(), slopes[k].begin(), slopes[k].end());  // in-tangent
        s.values.insert(s.values.end(), values[k].begin(), values[k].end());
        s.values.insert(s.values.end(), slopes[k].begin(), slopes[k].end());  // out-tangent
    }
    add_channel(anim, node, path, std::move(s));
}

/// Quaternion and its time derivative for a rotation about a fixed axis by θ with rate θ'.
std::vector<float> quat_values(const glm::vec3& axis, float theta) {
    const glm::quat q = axis_angle(axis, theta);
    return {q.x, q.y, q.z, q.w};
}
std::vector<float> quat_slope(const glm::vec3& axis, float theta, float rate) {
    const float c = std::cos(0.5f * theta), s = std::sin(0.5f * theta);
    return {0.5f * rate * axis.x * c, 0.5f * rate * axis.y * c, 0.5f * rate * axis.z * c,
            -0.5f * rate * s};
}

/// A closed body of revolution along Z from z0 to z1; `radii(t)` gives the X and Y semi-axes
/// at t ∈ [0,1] (zero at both ends). UVs wrap around (u) and run along the body (v).
GltfPrimitive body(float z0, float z1, int rings, int sides,
                   const std::function<glm::vec2(float)>& radii) {
    GltfPrimitive p;
    const uint32_t cols = uint32_t(sides + 1);
    for (int i = 0; i <= rings; ++i) {
        const float t = float(i) / float(rings);
        const glm::vec2 r = (i == 0 || i == rings) ? glm::vec2(0.0f) : radii(t);
        for (int j = 0; j <= sides; ++j) {
            const float th = 2.0f * kPi * float(j) / float(sides);
            p.positions.push_back({r.x * std::cos(th), r.y * std::sin(th), z0 + (z1 - z0) * t});
            p.uvs.push_back({float(j) / float(sides), t});
        }
    }
    for (uint32_t i = 0; i < uint32_t(rings); ++i)
        for (uint32_t j = 0; j < uint32_t(sides); ++j) {
            const uint32_t a = i * cols + j, b = a + 1, c = a + cols, d = c + 1;
            // (b−a)×(c−a) is the around-direction × the along-direction: outward when z1 > z0.
            if (z1 > z0) {
                p.triangles.push_back({a, b, c});
                p.triangles.push_back({b, d, c});
            } else {
                p.triangles.push_back({a, c, b});
                p.triangles.push_back({b, c, d});
            }
        }
    p.normals = core::vertex_normals(p.positions, p.triangles);
    // Vertices duplicated along the UV seam and at the poles share one normal.
    for (int i = 0; i <= rings; ++i) {
        const size_t row = size_t(i) * cols;
        if (i == 0 || i == rings) {
            const glm::vec3 pole(0.0f, 0.0f, (i == 0) == (z1 > z0) ? -1.0f : 1.0f);
            for (uint32_t j = 0; j < cols; ++j) p.normals[row + j] = pole;
        } else {
            const glm::vec3 n = glm::normalize(p.normals[row] + p.normals[row + sides]);
            p.normals[row] = p.normals[row + sides] = n;
        }
    }
    return p;
}

/// Appends `src` to `dst` (same attribute set).
void append(GltfPrimitive& dst, const GltfPrimitive& src) {
    const uint32_t base = uint32_t(dst.positions.size());
    dst.positions.insert(dst.positions.end(), src.positions.begin(), src.positions.end());
    dst.normals.insert(dst.normals.end(), src.normals.begin(), src.normals.end());
    dst.uvs.insert(dst.uvs.end(), src.uvs.begin(), src.uvs.end());
    for (const glm::uvec3& t : src.triangles) dst.triangles.push_back(t + glm::uvec3(base));
}

/// A flat fan in the XZ plane (normal +Y) from `centre` through `outline` in order.
GltfPrimitive fan(const glm::vec3& centre, const std::vector<glm::vec3>& outline, float uv_scale) {
    GltfPrimitive p;
    p.positions.push_back(centre);
    p.positions.insert(p.positions.end(), outline.begin(), outline.end());
    for (const glm::vec3& v : p.positions) {
        p.normals.push_back({0.0f, 1.0f, 0.0f});
        p.uvs.push_back({0.5f + 0.5f * v.x / uv_scale, 0.5f + 0.5f * v.z / uv_scale});
    }
    for (uint32_t i = 1; i + 1 < uint32_t(p.positions.size()); ++i) {
        // Choose the winding whose face normal is +Y.
        const glm::vec3 n = glm::cross(p.positions[i] - centre, p.positions[i + 1] - centre);
        if (n.y >= 0.0f)
            p.triangles.push_back({0, i, i + 1});
        else
            p.triangles.push_back({0, i + 1, i});
    }
    return p;
}

/// A small generated RGBA texture; `texel(x, y)` gives one grey-scale or colour value.
core::GltfImage texture(const std::string& name, int size,
                        const std::function<glm::vec3(int, int)>& texel) {
    core::GltfImage im;
    im.name = name;
    im.width = im.height = size;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const glm::vec3 c = glm::clamp(texel(x, y), 0.0f, 1.0f);
            im.rgba.insert(im.rgba.end(),
                           {uint8_t(std::lround(c.r * 255)), uint8_t(std::lround(c.g * 255)),
                            uint8_t(std::lround(c.b * 255)), 255});
        }
    return im;
}

core::GltfMaterial material(const std::string& name, const glm::vec4& colour, float metallic,
                            float roughness, int image, bool double_sided) {
    core::GltfMaterial m;
    m.name = name;
    m.base_color = colour;
    m.metallic = metallic;
    m.roughness = roughness;
    m.base_color_texture.image = image;
    m.is_double_sided = double_sided;
    return m;
}

/// Scales every length of an asset by `k`: positions, morph offsets, translations, inverse bind
/// translations and translation keyframes.
void scale_asset(GltfAsset& a, float k) {
    for (core::GltfMesh& mesh : a.meshes)
        for (GltfPrimitive& p : mesh.primitives) {
            for (glm::vec3& v : p.positions) v *= k;
            for (core::GltfMorphTarget& t : p.targets)
                for (glm::vec3& v : t.positions) v *= k;
        }
    for (GltfNode& n : a.nodes) n.translation *= k;
    for (core::GltfSkin& s : a.skins)
        for (glm::mat4& m : s.inverse_bind_matrices) m[3] = glm::vec4(glm::vec3(m[3]) * k, 1.0f);
    for (GltfAnimation& anim : a.animations)
        for (const GltfChannel& c : anim.channels)
            if (c.path == GltfPath::Translation)
                for (float& v : anim.samplers[c.sampler].values) v *= k;
    if (a.pivot) *a.pivot *= k;
}

/// Rescales `a` so that its rest pose has bounding radius 1 about its bounding-box centre.
GltfAsset normalised(GltfAsset a) {
    core::finalize_hierarchy(a);
    const core::Mesh rest = core::GltfPoser(std::make_shared<const GltfAsset>(a)).rest();
    const core::Bounds b = core::bounds_of(rest.positions);
    const glm::vec3 c = 0.5f * (b.min + b.max);
    float r = 0.0f;
    for (const glm::vec3& p : rest.positions) r = std::max(r, glm::length(p - c));
    scale_asset(a, 1.0f / r);
    a.forward = glm::vec3(0.0f, 0.0f, 1.0f);
    a.up = glm::vec3(0.0f, 1.0f, 0.0f);
    core::validate(a);
    return a;
}

GltfNode node(const std::string& name, const glm::vec3& translation = glm::vec3(0.0f),
              int mesh = -1) {
    GltfNode n;
    n.name = name;
    n.translation = translation;
    n.mesh = mesh;
    return n;
}

/// Lays out a winged brush: a root node, the body (mesh 0) and two wings (meshes 1 and 2)
/// placed at their hinges.
void add_winged_body(GltfAsset& a, const std::string& name, const GltfPrimitive& body,
                     const GltfPrimitive& left, const GltfPrimitive& right,
                     const glm::vec3& left_hinge, const glm::vec3& right_hinge) {
    a.meshes.push_back({"body", {body}, {}, {}});
    a.meshes.push_back({"wing_left", {left}, {}, {}});
    a.meshes.push_back({"wing_right", {right}, {}, {}});
    GltfNode root = node(name);
    root.children = {1, 2, 3};
    a.nodes = {root, node("body", {}, 0), node("wing_left", left_hinge, 1),
               node("wing_right", right_hinge, 2)};
    a.roots = {0};
}

/// Wing angle `angle(t)` lifts both tips of add_winged_body's wings: the right wing turns by
/// +angle about Z, the left by −angle.
void add_wing_beat(GltfAnimation& anim, const std::vector<float>& times,
                   const std::function<float(float)>& angle) {
    const glm::vec3 z(0, 0, 1);
    add_rotation(anim, 2, times, [&](float t) { return axis_angle(z, -angle(t)); });
    add_rotation(anim, 3, times, [&](float t) { return axis_angle(z, angle(t)); });
}

}  // namespace

GltfAsset make_fish() {
    GltfAsset a;
    a.path = "fish.glb";
    // Body from the tail base (z = −0.7) to the nose (z = 1), fuller toward the head.
    GltfPrimitive p = body(-0.7f, 1.0f, 20, 12, [](float t) {
        const float f = std::pow(positive_sin(kPi * std::pow(t, 1.3f)), 0.7f);
        return glm::vec2(0.16f * f, 0.3f * f);
    });
    // A forked tail fin in the YZ plane.
    const std::vector<glm::vec3> fin = {{0, 0.07f, -0.62f},
                                        {0, 0.34f, -1.0f},
                                        {0, 0.0f, -0.86f},
                                        {0, -0.34f, -1.0f},
                                        {0, -0.07f, -0.62f}};
    GltfPrimitive tail;
    for (const glm::vec3& v : fin) {
        tail.positions.push_back(v);
        tail.normals.push_back({1, 0, 0});
        tail.uvs.push_back({0.5f + v.y, -v.z - 0.6f});
    }
    tail.triangles = {{0, 2, 1}, {0, 4, 2}, {4, 3, 2}};
    append(p, tail);
    // Spine joints along Z; each vertex is shared by the two joints around it.
    const float joint_z[4] = {0.55f, 0.15f, -0.25f, -0.62f};
    for (const glm::vec3& v : p.positions) {
        glm::u16vec4 j(0);
        glm::vec4 w(0.0f);
        if (v.z >= joint_z[0]) {
            w.x = 1;
        } else if (v.z <= joint_z[3]) {
            j.x = 3;
            w.x = 1;
        } else {
            int i = 0;
            while (v.z < joint_z[i + 1]) ++i;
            const float s = (joint_z[i] - v.z) / (joint_z[i] - joint_z[i + 1]);
            j = glm::u16vec4(i, i + 1, 0, 0);
            w = glm::vec4(1.0f - s, s, 0.0f, 0.0f);
        }
        p.joints.push_back(j);
        p.weights.push_back(w);
    }
    p.material = 0;
    a.meshes.push_back({"fish", {p}, {}, {}});
    GltfNode fish = node("fish", glm::vec3(0.0f), 0);
    fish.skin = 0;
    a.nodes.push_back(fish);
    core::GltfSkin skin;
    skin.name = "spine";
    for (int i = 0; i < 4; ++i) {
        const float parent_z = i == 0 ? 0.0f : joint_z[i - 1];
        a.nodes.push_back(node("spine" + std::to_string(i), {0, 0, joint_z[i] - parent_z}));
        if (i > 0) a.nodes[size_t(i)].children.push_back(i + 1);
        skin.joints.push_back(i + 1);
        glm::mat4 ibm(1.0f);
        ibm[3] = glm::vec4(0.0f, 0.0f, -joint_z[i], 1.0f);
        skin.inverse_bind_matrices.push_back(ibm);
    }
    skin.skeleton = 1;
    a.skins.push_back(skin);
    a.roots = {0, 1};

    // swim: a travelling wave down the spine, growing toward the tail; loops after 1 s.
    GltfAnimation swim;
    swim.name = "swim";
    const float amp[4] = {0.04f, 0.1f, 0.18f, 0.32f};
    for (int i = 0; i < 4; ++i)
        add_rotation(swim, i + 1, key_times(1.0f, 17), [&, i](float t) {
            return axis_angle({0, 1, 0}, amp[i] * std::sin(2 * kPi * t - 0.9f * float(i)));
        });
    a.animations.push_back(swim);

    // turn: the body bends and the heading turns 90° to the left, eased by cubic splines.
    GltfAnimation turn;
    turn.name = "turn";
    const std::vector<float> tt = {0.0f, 0.75f, 1.5f};
    const glm::vec3 y(0, 1, 0);
    add_cubic(turn, 1, GltfPath::Rotation, tt,
              {quat_values(y, 0), quat_values(y, kPi / 4), quat_values(y, kPi / 2)},
              {quat_slope(y, 0, 0), quat_slope(y, kPi / 4, 1.5f * (kPi / 2) / 1.5f),
               quat_slope(y, kPi / 2, 0)});
    for (int i = 1; i < 4; ++i)
        add_cubic(turn, i + 1, GltfPath::Rotation, tt,
                  {quat_values(y, 0), quat_values(y, -0.3f), quat_values(y, 0)},
                  {quat_slope(y, 0, 0), quat_slope(y, -0.3f, 0), quat_slope(y, 0, 0)});
    a.animations.push_back(turn);

    a.images.push_back(texture("fish_scales", 16, [](int x, int y) {
        const bool scale = ((x / 2 + (y / 2) % 2) % 2) == 0;
        const float stripe = (y % 8 == 0) ? 0.75f : 1.0f;
        return glm::vec3((scale ? 1.0f : 0.85f) * stripe);
    }));
    a.materials.push_back(material("fish", {0.35f, 0.55f, 0.8f, 1.0f}, 0.1f, 0.45f, 0, true));
    return normalised(a);
}

GltfAsset make_butterfly() {
    GltfAsset a;
    a.path = "butterfly.glb";
    GltfPrimitive b = body(-0.4f, 0.4f, 10, 8, [](float t) {
        const float f = std::pow(positive_sin(kPi * t), 0.6f);
        return glm::vec2(0.06f * f);
    });
    b.material = 1;
    // The right wing's outline in the XZ plane around the hinge: fore wing toward +Z, hind
    // wing toward −Z, a notch between them.
    std::vector<glm::vec3> outline;
    for (int i = 0; i <= 24; ++i) {
        const float phi = deg(-95.0f + 175.0f * float(i) / 24.0f);
        const float bump = phi >= 0 ? std::pow(positive_sin(kPi * phi / deg(80)), 0.7f)
                                    : 0.75f * std::pow(positive_sin(kPi * -phi / deg(95)), 0.7f);
        const float r = 0.15f + 0.8f * bump;
        outline.push_back({r * std::cos(phi), 0.0f, r * std::sin(phi)});
    }
    GltfPrimitive right = fan(glm::vec3(0.0f), outline, 1.0f);
    for (glm::vec3& v : outline) v.x = -v.x;
    GltfPrimitive left = fan(glm::vec3(0.0f), outline, 1.0f);
    right.material = left.material = 0;
    add_winged_body(a, "butterfly", b, left, right, {-0.05f, 0, 0}, {0.05f, 0, 0});
    const auto wings = add_wing_beat;
    GltfAnimation spawn;
    spawn.name = "spawn";
    wings(spawn, key_times(1.0f, 11), [](float t) { return deg(80.0f - 65.0f * smoothstep(t)); });
    add_vec3(spawn, 0, GltfPath::Scale, key_times(1.0f, 11),
             [](float t) { return glm::vec3(0.3f + 0.7f * smoothstep(t)); });
    a.animations.push_back(spawn);
    GltfAnimation idle;
    idle.name = "idle";
    wings(idle, key_times(2.0f, 33),
          [](float t) { return deg(25.0f + 20.0f * std::sin(2 * kPi * t)); });
    a.animations.push_back(idle);
    GltfAnimation takeoff;
    takeoff.name = "takeoff";
    wings(takeoff, key_times(1.0f, 49),
          [](float t) { return deg(30.0f + 50.0f * std::sin(2 * kPi * 6 * t)); });
    add_vec3(takeoff, 0, GltfPath::Translation, key_times(1.0f, 49),
             [](float t) { return glm::vec3(0.0f, 2.0f * t * t + 0.5f * t, 1.2f * t); });
    a.animations.push_back(takeoff);

    a.images.push_back(texture("butterfly_wing", 16, [](int x, int y) {
        const bool edge = x < 2 || x > 13 || y < 2 || y > 13;
        const bool vein = x == y || x == 15 - y || x == 8;
        const bool spot = edge && (x + y) % 5 == 0;
        return glm::vec3(spot ? 1.0f : edge ? 0.08f : vein ? 0.25f : 1.0f);
    }));
    a.materials.push_back(material("wing", {1.0f, 0.55f, 0.12f, 1.0f}, 0.0f, 0.6f, 0, true));
    a.materials.push_back(material("body", {0.12f, 0.08f, 0.05f, 1.0f}, 0.0f, 0.8f, -1, false));
    return normalised(a);
}

GltfAsset make_bird() {
    GltfAsset a;
    a.path = "bird.glb";
    GltfPrimitive b = body(-0.9f, 0.7f, 16, 10, [](float t) {
        const float f = std::pow(positive_sin(kPi * std::pow(t, 1.2f)), 0.6f);
        return glm::vec2(0.17f * f, 0.2f * f);
    });
    // Tapered wings in the XZ plane, four strips from shoulder to tip.
    auto wing = [](float side) {
        GltfPrimitive w;
        for (int s = 0; s <= 4; ++s) {
            const float u = float(s) / 4.0f;
            const float x = side * 0.92f * u;
            for (float z : {0.18f - 0.25f * std::pow(u, 1.5f), -0.22f + 0.05f * u}) {
                w.positions.push_back({x, 0.0f, z});
                w.normals.push_back({0.0f, 1.0f, 0.0f});
                w.uvs.push_back({u, z + 0.5f});
            }
        }
        for (uint32_t s = 0; s < 4; ++s) {
            const uint32_t f0 = 2 * s, b0 = f0 + 1, f1 = f0 + 2, b1 = f0 + 3;
            // Face normal +Y for either side: (f1−f0)×(b0−f0) points up when x grows (side > 0).
            if (side > 0) {
                w.triangles.push_back({f0, f1, b0});
                w.triangles.push_back({b0, f1, b1});
            } else {
                w.triangles.push_back({f0, b0, f1});
                w.triangles.push_back({b0, b1, f1});
            }
        }
        return w;
    };
    GltfPrimitive left = wing(-1.0f), right = wing(1.0f);
    b.material = left.material = right.material = 0;
    add_winged_body(a, "bird", b, left, right, {-0.12f, 0.05f, 0.1f}, {0.12f, 0.05f, 0.1f});
    const auto wings = add_wing_beat;
    const glm::vec3 z(0, 0, 1);
    GltfAnimation flap;
    flap.name = "flap";
    wings(flap, key_times(0.5f, 25),
          [](float t) { return deg(10.0f + 45.0f * std::sin(2 * kPi * t / 0.5f)); });
    // The body bobs against the wing beat: y = −0.04·sin(2πt/0.5), as a cubic spline with exact
    // slopes.
    std::vector<std::vector<float>> bob, bob_slope;
    const std::vector<float> bt = key_times(0.5f, 5);
    for (float t : bt) {
        const float w = 2 * kPi / 0.5f;
        bob.push_back({0.0f, -0.04f * std::sin(w * t), 0.0f});
        bob_slope.push_back({0.0f, -0.04f * w * std::cos(w * t), 0.0f});
    }
    add_cubic(flap, 0, GltfPath::Translation, bt, bob, bob_slope);
    a.animations.push_back(flap);
    GltfAnimation glide;
    glide.name = "glide";
    wings(glide, key_times(2.0f, 9), [](float t) { return deg(4.0f + 3.0f * std::sin(kPi * t)); });
    add_rotation(glide, 0, key_times(2.0f, 9),
                 [&](float t) { return axis_angle(z, 0.08f * std::sin(kPi * t)); });
    a.animations.push_back(glide);

    a.images.push_back(texture("bird_feathers", 16, [](int x, int y) {
        const float stripe = (y % 4) < 2 ? 1.0f : 0.75f;
        const float shaft = x == 8 ? 0.85f : 1.0f;
        return glm::vec3(stripe * shaft);
    }));
    a.materials.push_back(material("feathers", {0.45f, 0.38f, 0.3f, 1.0f}, 0.0f, 0.7f, 0, true));
    return normalised(a);
}

namespace {

/// A capsule along +Y (y0 < y1, rounded ends of `radius`) as a body of revolution, turned from
/// body()'s Z axis onto Y by a rotation (winding kept).
GltfPrimitive capsule_y(float y0, float y1, float radius, int rings, int sides) {
    const float length = y1 - y0;
    GltfPrimitive p = body(y0, y1, rings, sides, [&](float t) {
        const float z = length * t;
        const float d = std::max(0.0f, std::max(radius - z, z - (length - radius)));
        const float r = std::sqrt(std::max(0.0f, radius * radius - d * d));
        return glm::vec2(r);
    });
    for (glm::vec3& v : p.positions) v = {v.x, v.z, -v.y};
    for (glm::vec3& n : p.normals) n = {n.x, n.z, -n.y};
    return p;
}

}  // namespace

GltfAsset make_dancer() {
    GltfAsset a;
    a.path = "dancer.glb";
    // Parts as capsules in their node's space; each node hinges at its joint.
    a.meshes.push_back({"torso", {capsule_y(-0.1f, 0.57f, 0.15f, 14, 14)}, {}, {}});
    a.meshes.push_back({"head", {capsule_y(0.0f, 0.24f, 0.11f, 10, 14)}, {}, {}});
    a.meshes.push_back({"arm", {capsule_y(-0.57f, 0.0f, 0.045f, 12, 10)}, {}, {}});
    a.meshes.push_back({"leg", {capsule_y(-0.92f, 0.0f, 0.065f, 12, 10)}, {}, {}});
    // Across the chest from one shoulder joint to the other (turned onto X by its node).
    a.meshes.push_back({"shoulders", {capsule_y(-0.23f, 0.23f, 0.06f, 8, 10)}, {}, {}});
    for (core::GltfMesh& m : a.meshes) m.primitives[0].material = 0;
    a.nodes = {
        node("hips", {0.0f, 0.95f, 0.0f}),          node("torso", {0.0f, 0.05f, 0.0f}, 0),
        node("head", {0.0f, 0.62f, 0.0f}, 1),       node("arm_left", {-0.21f, 0.47f, 0.0f}, 2),
        node("arm_right", {0.21f, 0.47f, 0.0f}, 2), node("leg_left", {-0.09f, 0.0f, 0.0f}, 3),
        node("leg_right", {0.09f, 0.0f, 0.0f}, 3),  node("shoulders", {0.0f, 0.47f, 0.0f}, 4)};
    a.nodes[0].children = {1, 5, 6};
    a.nodes[1].children = {2, 3, 4, 7};
    a.roots = {0};
    // Arms rest 20° out from the sides (an A pose), so that they hang clear of a garment.
    const glm::vec3 y(0, 1, 0), z(0, 0, 1);
    const float rest_arm = deg(20.0f);
    a.nodes[3].rotation = axis_angle(z, -rest_arm);
    a.nodes[4].rotation = axis_angle(z, rest_arm);
    a.nodes[7].rotation = axis_angle(z, deg(90.0f));

    // dance (4 s loop): the hips sway side to side every 2 s with a small bounce and a tilt,
    // the body turns ±30° about the vertical over the 4 s, the chest counter-tilts, and each
    // arm is raised in turn (right 0.6-1.8 s, left 2.2-3.4 s, up to 120° from the side).
    GltfAnimation dance;
    dance.name = "dance";
    const std::vector<float> times = key_times(4.0f, 97);
    const float w = 2.0f * kPi / 2.0f;
    add_vec3(dance, 0, GltfPath::Translation, times, [&](float t) {
        return glm::vec3(0.06f * std::sin(w * t), 0.95f + 0.015f * std::sin(2.0f * w * t), 0.0f);
    });
    add_rotation(dance, 0, times, [&](float t) {
        return axis_angle(y, deg(30.0f) * std::sin(2.0f * kPi * t / 4.0f)) *
               axis_angle(z, 0.06f * std::sin(w * t));
    });
    add_rotation(dance, 1, times, [&](float t) { return axis_angle(z, -0.1f * std::sin(w * t)); });
    auto raise = [](float t, float start, float end) {
        if (t <= start || t >= end) return 0.0f;
        const float s = std::sin(kPi * (t - start) / (end - start));
        return s * s;
    };
    add_rotation(dance, 3, times, [&](float t) {
        return axis_angle(z, -(rest_arm + deg(100.0f) * raise(t, 2.2f, 3.4f)));
    });
    add_rotation(dance, 4, times, [&](float t) {
        return axis_angle(z, rest_arm + deg(100.0f) * raise(t, 0.6f, 1.8f));
    });
    a.animations.push_back(dance);
    a.materials.push_back(material("skin", {0.8f, 0.62f, 0.5f, 1.0f}, 0.0f, 0.55f, -1, false));
    core::finalize_hierarchy(a);
    a.forward = glm::vec3(0.0f, 0.0f, 1.0f);
    a.up = glm::vec3(0.0f, 1.0f, 0.0f);
    core::validate(a);
    return a;
}

const std::vector<ShippedBrush>& shipped_brushes() {
    static const std::vector<ShippedBrush> list = {{"fish.glb", make_fish},
                                                   {"butterfly.glb", make_butterfly},
                                                   {"bird.glb", make_bird},
                                                   {"dancer.glb", make_dancer}};
    return list;
}

}  // namespace mstamp::tools
