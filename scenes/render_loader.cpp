// The `render` section of a scene file: camera, lights, materials, base and set geometry,
// settings, AOVs, motion blur and output, every problem recorded with its JSON pointer.
#include "scenes/render_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <map>
#include <set>

#include "core/error.h"
#include "core/io/frame_pattern.h"
#include "core/io/frame_reader.h"
#include "core/mesh_geometry.h"
#include "scenes/loader_util.h"
#include "scenes/render_limits.h"

namespace mstamp::scenes {

namespace {

namespace fs = std::filesystem;
using core::JsonNode;
using render::MaterialDesc;
using render::MeshDesc;

const std::vector<std::string> kAovNames = {"albedo", "N", "Z", "stamp_id", "cluster_id", "brush",
                                            "crypto_stamp", "crypto_brush", "spp"};

bool is_finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// A colour key: three numbers >= 0.
glm::vec3 color(JsonNode& node, const std::string& key, const glm::vec3& fallback) {
    const glm::vec3 c = node.vec3(key, fallback);
    if (!is_finite(c) || c.x < 0 || c.y < 0 || c.z < 0) node.error_at(key, "a colour must be three numbers >= 0");
    return c;
}

/// A number key that must be > 0 (or >= 0 with `allow_zero`).
double positive(JsonNode& node, const std::string& key, double fallback, bool allow_zero = false) {
    const double v = node.number(key, fallback);
    if (!std::isfinite(v) || v < 0 || (!allow_zero && v == 0))
        node.error_at(key, std::string("must be ") + (allow_zero ? ">= 0" : "> 0") + ", got " +
                               node.json()[key].dump());
    return v;
}

/// A unit direction key (non-zero).
glm::vec3 direction(JsonNode& node, const std::string& key, const glm::vec3& fallback) {
    const glm::vec3 d = node.vec3(key, fallback);
    if (!is_finite(d) || glm::dot(d, d) == 0) {
        node.error_at(key, "must be a non-zero direction");
        return fallback;
    }
    return glm::normalize(d);
}

// --- camera -------------------------------------------------------------------------------

render::CameraDesc parse_camera_fields(JsonNode& node) {
    render::CameraDesc c;
    c.position = node.vec3("position", c.position);
    c.look_at = node.vec3("look_at", c.look_at);
    c.up = node.vec3("up", c.up);
    c.fov_degrees = float(node.number("fov", c.fov_degrees));
    if (!(c.fov_degrees > 0 && c.fov_degrees < 180)) node.error_at("fov", "must be in (0, 180) degrees");
    c.aperture_radius = float(positive(node, "aperture", 0.0, true));
    c.focus_distance = float(positive(node, "focus_distance", 0.0, true));
    if (glm::length(c.look_at - c.position) == 0) node.error("look_at must differ from position");
    else if (glm::length(glm::cross(c.look_at - c.position, c.up)) == 0)
        node.error_at("up", "must not be parallel to the view direction");
    return c;
}

std::vector<render::CameraKey> parse_camera(JsonNode node) {
    if (!node.expect_object()) return {};
    std::vector<render::CameraKey> keys;
    if (auto k = node.get("keys")) {
        for (JsonNode key : k->elements()) {
            if (!key.expect_object()) continue;
            render::CameraKey ck;
            auto frame = key.number("frame");
            if (!frame) key.error("missing key 'frame'");
            ck.time = frame.value_or(0.0);
            ck.camera = parse_camera_fields(key);
            if (!keys.empty() && ck.time <= keys.back().time)
                key.error_at("frame", "camera keys must have increasing frames");
            keys.push_back(ck);
            key.finish();
        }
        if (keys.empty()) k->error("needs at least one key");
        for (const char* other : {"position", "look_at", "up", "fov", "aperture", "focus_distance"})
            if (node.has(other)) node.error_at(other, "give either 'keys' or a still camera, not both");
    } else {
        keys.push_back({0.0, parse_camera_fields(node)});
    }
    node.finish();
    return keys;
}

// --- materials ----------------------------------------------------------------------------

MaterialDesc parse_material(const std::string& name, JsonNode node, const std::string& dir) {
    MaterialDesc m;
    m.name = name;
    if (!node.expect_object()) return m;
    const std::string type =
        node.choice("type", {"lambert", "principled", "metallic_roughness", "dielectric"}, "principled");
    m.type = type == "lambert"      ? MaterialDesc::Type::Lambert
             : type == "dielectric" ? MaterialDesc::Type::Dielectric
                                    : MaterialDesc::Type::MetallicRoughness;
    m.base_color = color(node, "base_color", m.base_color);
    m.metallic = float(node.number("metallic", m.metallic));
    if (m.metallic < 0 || m.metallic > 1) node.error_at("metallic", "must be in [0, 1]");
    m.roughness = float(node.number("roughness", m.roughness));
    if (m.roughness < 0 || m.roughness > 1) node.error_at("roughness", "must be in [0, 1]");
    m.ior = float(node.number("ior", m.ior));
    if (!(m.ior >= 1)) node.error_at("ior", "must be >= 1");
    m.absorption = color(node, "absorption", m.absorption);
    m.emission = color(node, "emission", m.emission);
    m.opacity = float(node.number("opacity", m.opacity));
    if (m.opacity < 0 || m.opacity > 1) node.error_at("opacity", "must be in [0, 1]");
    for (auto [key, field] : {std::pair{"base_color_texture", &m.base_color_texture},
                              std::pair{"metallic_roughness_texture", &m.metallic_roughness_texture},
                              std::pair{"emission_texture", &m.emission_texture}}) {
        if (auto path = node.string(key)) {
            *field = resolve_path(dir, *path);
            check_exists(node, key, *field);
        }
    }
    node.finish();
    return m;
}

/// Materials by name, and which of them some object uses.
struct MaterialTable {
    std::map<std::string, MaterialDesc> by_name;
    std::vector<std::string> order;
    std::set<std::string> used;

    /// The material named by `key` of `node` (or `fallback` when the key is absent).
    std::optional<MaterialDesc> lookup(JsonNode& node, const std::string& key, const MaterialDesc& fallback) {
        auto name = node.string(key);
        if (!name) return fallback;
        auto it = by_name.find(*name);
        if (it == by_name.end()) {
            auto near = core::closest_match(*name, order);
            node.error_at(key, "no material named '" + *name + "'" +
                                   (near ? " (did you mean '" + *near + "'?)" : "") +
                                   (order.empty() ? " (render/materials is empty)" : ""));
            return std::nullopt;
        }
        used.insert(*name);
        return it->second;
    }
};

// --- set geometry -------------------------------------------------------------------------

/// Appends a planar quad with corners c ± u ± v, facing along cross(u, v).
void add_quad(MeshDesc& mesh, const glm::vec3& c, const glm::vec3& u, const glm::vec3& v) {
    const auto base = uint32_t(mesh.positions.size());
    const glm::vec3 n = glm::normalize(glm::cross(u, v));
    for (const glm::vec2 s : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
        mesh.positions.push_back(c + s.x * u + s.y * v);
        mesh.normals.push_back(n);
        mesh.uvs.push_back(0.5f * (s + 1.0f));
    }
    mesh.triangles.push_back({base, base + 1, base + 2});
    mesh.triangles.push_back({base, base + 2, base + 3});
}

/// Two axes spanning the plane orthogonal to unit `n`, with cross(u, v) = n.
std::pair<glm::vec3, glm::vec3> tangent_frame(const glm::vec3& n) {
    const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 u = glm::normalize(glm::cross(helper, n));
    return {u, glm::cross(n, u)};
}

MeshDesc plane_mesh(JsonNode& node) {
    MeshDesc m;
    const glm::vec3 center = node.vec3("center", glm::vec3(0.0f));
    const glm::vec3 n = direction(node, "normal", glm::vec3(0, 1, 0));
    const auto size = node.numbers("size", 2, {20.0, 20.0});
    if (!(size[0] > 0 && size[1] > 0)) node.error_at("size", "must be two numbers > 0");
    auto [u, v] = tangent_frame(n);
    add_quad(m, center, u * float(0.5 * size[0]), v * float(0.5 * size[1]));
    return m;
}

MeshDesc box_mesh(JsonNode& node) {
    MeshDesc m;
    const glm::vec3 center = node.vec3("center", glm::vec3(0.0f));
    const glm::vec3 h = 0.5f * node.vec3("size", glm::vec3(1.0f));
    if (!(h.x > 0 && h.y > 0 && h.z > 0)) node.error_at("size", "must be three numbers > 0");
    for (int axis = 0; axis < 3; ++axis)
        for (const float side : {-1.0f, 1.0f}) {
            glm::vec3 n(0.0f), u(0.0f), v(0.0f);
            n[axis] = side;
            u[(axis + 1) % 3] = h[(axis + 1) % 3];
            v[(axis + 2) % 3] = h[(axis + 2) % 3];
            if (side < 0) std::swap(u, v);
            add_quad(m, center + n * h[axis], u, v);
        }
    return m;
}

/// The obstacle of the fluid scenarios: the part above the ground of a cylinder whose circle
/// has a chord of `width` at the base and rises `height` above it, extruded along `axis`.
MeshDesc bump_mesh(JsonNode& node) {
    MeshDesc m;
    const glm::vec3 base = node.vec3("base", glm::vec3(0.0f));
    const float height = float(positive(node, "height", 0.3));
    const float width = float(positive(node, "width", 2.0));
    const glm::vec3 axis = direction(node, "axis", glm::vec3(0, 0, 1));
    const float length = float(positive(node, "length", 4.0));
    if (!(height > 0 && width > 0 && length > 0)) return m;
    const float radius = (0.25f * width * width + height * height) / (2.0f * height);
    const glm::vec3 center = base + glm::vec3(0, height - radius, 0);
    // The arc runs over the top between the two points where the circle meets the base.
    const glm::vec3 up(0, 1, 0);
    const glm::vec3 across = glm::normalize(glm::cross(up, axis));
    const float half_angle = std::asin(std::clamp(0.5f * width / radius, 0.0f, 1.0f));
    const float span = height > radius ? glm::pi<float>() - half_angle : half_angle;
    const int segments = 64;
    for (int i = 0; i <= segments; ++i) {
        const float a = -span + 2.0f * span * float(i) / float(segments);
        const glm::vec3 n = std::cos(a) * up + std::sin(a) * across;
        for (const float s : {-0.5f, 0.5f}) {
            m.positions.push_back(center + radius * n + s * length * axis);
            m.normals.push_back(n);
            m.uvs.push_back({float(i) / float(segments), s + 0.5f});
        }
        if (i == 0) continue;
        const auto b = uint32_t(2 * i);
        // Counter-clockwise seen from outside (along n).
        if (glm::dot(glm::cross(across, axis), up) > 0) {
            m.triangles.push_back({b - 2, b, b + 1});
            m.triangles.push_back({b - 2, b + 1, b - 1});
        } else {
            m.triangles.push_back({b - 2, b + 1, b});
            m.triangles.push_back({b - 2, b - 1, b + 1});
        }
    }
    return m;
}

MeshDesc file_mesh(JsonNode& node, const std::string& dir) {
    MeshDesc m;
    const glm::vec3 translate = node.vec3("translate", glm::vec3(0.0f));
    const float scale = float(positive(node, "scale", 1.0));
    auto path = node.string("path");
    if (!path) {
        node.error("missing key 'path'");
        return m;
    }
    const std::string full = resolve_path(dir, *path);
    std::error_code ec;
    if (!fs::exists(full, ec)) {
        node.error_at("path", "no such file: " + full);
        return m;
    }
    try {
        core::Frame f = core::read_frame_file(full);
        f.validate(full);
        if (!f.is_mesh()) {
            node.error_at("path", full + " has no faces");
            return m;
        }
        m.positions = f.positions;
        for (glm::vec3& p : m.positions) p = p * scale + translate;
        m.triangles = f.triangles;
        m.normals = f.has_normals() ? f.normals : core::vertex_normals(m.positions, m.triangles);
    } catch (const Error& e) {
        node.record(std::string(node.where()) + "/path: " + e.what());
    }
    return m;
}

void parse_set_item(JsonNode node, const std::string& dir, MaterialTable& materials, RenderDesc& r,
                    const MaterialDesc& fallback, const std::string& colliders_pattern) {
    render::SetDesc& set = r.set;
    if (!node.expect_object()) return;
    const std::string type =
        node.choice("type", {"plane", "box", "sphere", "bump", "file", "colliders"}, "plane");
    if (!node.has("type")) node.error("missing key 'type' (plane, box, sphere, bump, file or colliders)");
    std::optional<MaterialDesc> material = materials.lookup(node, "material", fallback);
    const int index = int(set.materials.size());
    if (type == "colliders") {
        // The simulation writes them as it runs: they are looked for when a frame renders.
        if (colliders_pattern.empty())
            node.error_at("type", "'colliders' draws the moving colliders of 'input.simulate', and "
                                  "this scene's input is not simulated");
        r.animated_set.push_back({colliders_pattern, material.value_or(fallback), node.where()});
        node.finish();
        return;
    }
    if (type == "sphere") {
        render::SphereSetDesc s;
        s.centers.push_back(node.vec3("center", glm::vec3(0.0f)));
        s.radii.push_back(float(positive(node, "radius", 1.0)));
        s.material = index;
        s.name = node.pointer();
        set.spheres.push_back(std::move(s));
    } else {
        MeshDesc m = type == "plane" ? plane_mesh(node)
                     : type == "box" ? box_mesh(node)
                     : type == "bump" ? bump_mesh(node)
                                      : file_mesh(node, dir);
        m.material = index;
        m.name = node.pointer();
        if (!m.triangles.empty()) set.meshes.push_back(std::move(m));
    }
    set.materials.push_back(material.value_or(fallback));
    node.finish();
}

// --- lights -------------------------------------------------------------------------------

void parse_light(JsonNode node, RenderDesc& r) {
    if (!node.expect_object()) return;
    const std::string type = node.choice("type", {"sun", "area"}, "sun");
    if (!node.has("type")) node.error("missing key 'type' (sun or area)");
    const glm::vec3 c = color(node, "color", glm::vec3(1.0f));
    const float intensity = float(positive(node, "intensity", type == "sun" ? 3.0 : 10.0, true));
    if (type == "sun") {
        render::SunDesc s;
        s.direction = direction(node, "direction", s.direction);
        s.color = c;
        s.irradiance = intensity;
        s.angular_diameter_degrees = float(positive(node, "angle", s.angular_diameter_degrees, true));
        r.suns.push_back(s);
    } else {
        // An emissive quad facing `look_at`, as set geometry.
        const glm::vec3 position = node.vec3("position", glm::vec3(0, 5, 0));
        const glm::vec3 look_at = node.vec3("look_at", glm::vec3(0.0f));
        const auto size = node.numbers("size", 2, {1.0, 1.0});
        if (!(size[0] > 0 && size[1] > 0)) node.error_at("size", "must be two numbers > 0");
        if (glm::length(look_at - position) == 0) {
            node.error("look_at must differ from position");
        } else {
            const glm::vec3 n = glm::normalize(look_at - position);
            auto [u, v] = tangent_frame(n);
            MeshDesc m;
            m.name = node.pointer();
            add_quad(m, position, u * float(0.5 * size[0]), v * float(0.5 * size[1]));
            MaterialDesc e;
            e.name = "light " + node.pointer();
            e.type = MaterialDesc::Type::Lambert;
            e.base_color = glm::vec3(0.0f);
            e.emission = c * intensity;
            m.material = int(r.set.materials.size());
            r.set.materials.push_back(e);
            r.set.meshes.push_back(std::move(m));
        }
    }
    node.finish();
}

render::EnvironmentDesc parse_environment(JsonNode node, const std::string& dir) {
    render::EnvironmentDesc e;
    if (!node.expect_object()) return e;
    const std::string type = node.choice("type", {"none", "constant", "sky", "map"}, "sky");
    e.type = type == "none"       ? render::EnvironmentDesc::Type::None
             : type == "constant" ? render::EnvironmentDesc::Type::Constant
             : type == "map"      ? render::EnvironmentDesc::Type::Map
                                  : render::EnvironmentDesc::Type::Sky;
    e.color = color(node, "color", e.color);
    e.zenith = color(node, "zenith", e.zenith);
    e.horizon = color(node, "horizon", e.horizon);
    e.ground = color(node, "ground", e.ground);
    e.intensity = float(positive(node, "intensity", e.intensity, true));
    e.rotation_degrees = float(node.number("rotation", 0.0));
    if (auto path = node.string("path")) {
        e.path = resolve_path(dir, *path);
        check_exists(node, "path", e.path);
    } else if (e.type == render::EnvironmentDesc::Type::Map) {
        node.error("missing key 'path' (type map)");
    }
    node.finish();
    return e;
}

void parse_base(JsonNode node, MaterialTable& materials, RenderDesc& r) {
    if (!node.expect_object()) return;
    const std::string mode = node.choice("mode", {"mesh", "surface", "spheres", "hidden"},
                                         r.base.mode == render::BaseMode::Mesh ? "mesh" : "surface");
    r.base.mode = mode == "mesh"      ? render::BaseMode::Mesh
                  : mode == "surface" ? render::BaseMode::Surface
                  : mode == "spheres" ? render::BaseMode::Spheres
                                      : render::BaseMode::Hidden;
    if (auto m = materials.lookup(node, "material", r.base_material)) r.base_material = *m;
    r.base.material = 0;
    render::SurfacingSettings& s = r.base.surfacing;
    const double radius = positive(node, "radius", mode == "spheres" ? r.base.sphere_radius : s.particle_radius);
    r.base.sphere_radius = float(radius);
    s.particle_radius = float(radius);
    s.voxel_size = float(positive(node, "voxel_size", s.voxel_size));
    s.smoothing_iterations = node.integer("smoothing", s.smoothing_iterations);
    if (s.smoothing_iterations < 0) node.error_at("smoothing", "must be >= 0");
    s.adaptivity = float(node.number("adaptivity", s.adaptivity));
    if (s.adaptivity < 0 || s.adaptivity > 1) node.error_at("adaptivity", "must be in [0, 1]");
    const std::string surfacing = node.choice(
        "surfacing", {"spheres", "smooth"}, s.method == render::SurfacingSettings::Method::Smooth ? "smooth" : "spheres");
    s.method = surfacing == "smooth" ? render::SurfacingSettings::Method::Smooth : render::SurfacingSettings::Method::Spheres;
    if (node.has("search_radius")) {
        s.search_radius = float(positive(node, "search_radius", s.search_radius));
        if (s.search_radius < s.particle_radius)
            node.error_at("search_radius", "must be at least the radius (" + std::to_string(s.particle_radius) + ")");
    }
    s.min_neighbours = node.integer("min_neighbours", s.min_neighbours);
    if (s.min_neighbours < 0 || s.min_neighbours > 1000) node.error_at("min_neighbours", "must be in [0, 1000]");
    if (r.base.mode == render::BaseMode::Surface && s.voxel_size > 0 && s.particle_radius < 1.5f * s.voxel_size)
        node.error_at("radius", "must span at least 1.5 voxels (voxel_size " + std::to_string(s.voxel_size) + ")");
    node.finish();
}

AovSet parse_aovs(JsonNode node) {
    AovSet a{false, false, false, false, false, false, false, false};
    bool* flags[] = {&a.albedo, &a.normal, &a.depth, &a.stamp_id, &a.cluster_id, &a.brush, &a.crypto_stamp,
                     &a.crypto_brush, &a.spp};
    for (JsonNode e : node.elements()) {
        const std::string name = e.as_string();
        auto it = std::find(kAovNames.begin(), kAovNames.end(), name);
        if (it == kAovNames.end()) {
            auto near = core::closest_match(name, kAovNames);
            std::string all;
            for (const std::string& n : kAovNames) all += (all.empty() ? "" : ", ") + n;
            e.error("unknown AOV '" + name + "'" + (near ? " (did you mean '" + *near + "'?)" : "") + "; AOVs: " + all);
            continue;
        }
        *flags[it - kAovNames.begin()] = true;
    }
    return a;
}

MotionBlurDesc parse_motion_blur(JsonNode node) {
    MotionBlurDesc m;
    if (node.json().is_boolean()) {
        m.enabled = node.json().get<bool>();
        return m;
    }
    if (!node.expect_object()) return m;
    m.enabled = node.boolean("enabled", true);
    const auto shutter = node.numbers("shutter", 2, {m.open, m.close});
    m.open = shutter[0];
    m.close = shutter[1];
    if (!(m.open >= -1 && m.close <= 1 && m.open < m.close))
        node.error_at("shutter", "must be [open, close] frames with -1 <= open < close <= 1");
    node.finish();
    return m;
}

}  // namespace

const std::vector<std::string>& AovSet::names() { return kAovNames; }

RenderDesc parse_render(JsonNode node, const std::string& dir, const std::string& scene_stem,
                        const std::string& input_type, const std::string& colliders_pattern) {
    RenderDesc r;
    r.where = node.where();
    r.base.mode = input_type == "mesh" ? render::BaseMode::Mesh : render::BaseMode::Surface;
    r.output = resolve_path(dir, "out/" + scene_stem + ".####.exr");
    if (!node.expect_object()) return r;

    const auto resolution = node.numbers("resolution", 2, {double(r.width), double(r.height)});
    const auto whole = [](double v) { return v >= 1 && v <= kMaxImageSide && std::floor(v) == v; };
    if (whole(resolution[0]) && whole(resolution[1]) &&
        check_image_size((long long)resolution[0], (long long)resolution[1]).empty()) {
        r.width = int(resolution[0]);
        r.height = int(resolution[1]);
    } else {
        node.error_at("resolution", "must be two whole numbers, each in [1, " +
                                        std::to_string(kMaxImageSide) + "], at most " +
                                        std::to_string(kMaxImagePixels) + " pixels in all");
    }
    r.samples = node.integer("samples", r.samples);
    if (r.samples < 1 || r.samples > kMaxSamples)
        node.error_at("samples", "must be in [1, " + std::to_string(kMaxSamples) + "]");
    r.noise_target = float(positive(node, "noise_target", 0.0, true));
    r.transparent_shadows = node.boolean("transparent_shadows", false);
    r.min_samples = node.integer("min_samples", 0);
    if (r.min_samples < 0 || r.min_samples > r.samples)
        node.error_at("min_samples", "must be in [0, samples] (0 is max(8, samples / 16))");
    const int seed = node.integer("seed", int(r.seed));
    if (seed < 0) node.error_at("seed", "must be >= 0");
    r.seed = uint32_t(std::max(seed, 0));
    r.max_depth = node.integer("max_depth", r.max_depth);
    if (r.max_depth < 1) node.error_at("max_depth", "must be >= 1");
    r.clamp = float(positive(node, "clamp", 0.0, true));

    if (auto cam = node.require("camera")) r.camera = parse_camera(*cam);

    // Materials first: everything else refers to them by name.
    MaterialTable materials;
    std::vector<JsonNode> material_nodes;
    if (auto mats = node.get("materials")) {
        if (mats->expect_object())
            for (auto& [name, m] : mats->members()) {
                materials.by_name[name] = parse_material(name, m, dir);
                materials.order.push_back(name);
                material_nodes.push_back(m);
            }
    }
    r.base_material.name = "base";
    r.base_material.base_color = glm::vec3(0.7f);
    r.base_material.roughness = 0.6f;
    r.stamp_material.name = "stamp";
    MaterialDesc ground;
    ground.name = "set";
    ground.type = MaterialDesc::Type::Lambert;
    ground.base_color = glm::vec3(0.6f);

    if (auto lights = node.get("lights")) {
        for (JsonNode l : lights->elements()) parse_light(l, r);
    } else {
        r.suns.push_back(render::SunDesc{});
    }
    r.environment.type = render::EnvironmentDesc::Type::Sky;
    if (auto env = node.get("environment")) r.environment = parse_environment(*env, dir);
    if (auto base = node.get("base")) parse_base(*base, materials, r);
    if (auto set = node.get("set"))
        for (JsonNode item : set->elements())
            parse_set_item(item, dir, materials, r, ground, colliders_pattern);
    if (auto stamps = node.get("stamps")) {
        if (stamps->expect_object()) {
            if (auto m = materials.lookup(*stamps, "material", r.stamp_material)) r.stamp_material = *m;
            stamps->finish();
        }
    }
    if (auto aovs = node.get("aovs")) r.aovs = parse_aovs(*aovs);
    if (auto mb = node.get("motion_blur")) r.motion_blur = parse_motion_blur(*mb);
    if (auto color = node.get("color")) {
        if (color->expect_object()) {
            r.display.where = color->where();
            if (auto c = color->string("config")) r.display.config = *c == "$OCIO" ? *c : resolve_path(dir, *c);
            if (auto d = color->string("display")) r.display.display = *d;
            if (auto v = color->string("view")) r.display.view = *v;
            if (auto t = color->string("texture_space")) r.display.texture_space = *t;
            color->finish();
            // A config that cannot be used is an error of the scene, found before any frame.
            try {
                render::make_display(r.display);
                render::make_texture_decoder(r.display);
            } catch (const Error& e) {
                color->error_at("config", e.message());
            }
        }
    }
    if (auto out = node.string("output")) {
        r.output = resolve_path(dir, *out);
        if (fs::path(r.output).extension() != ".exr") node.error_at("output", "must name .exr files, got " + *out);
        try {
            if (!core::FramePattern(r.output).is_sequence())
                node.error_at("output", "must hold a frame field (#### or %04d), got " + *out);
        } catch (const Error& e) {
            node.error_at("output", e.message());
        }
    }
    for (size_t i = 0; i < materials.order.size(); ++i)
        if (!materials.used.count(materials.order[i]))
            material_nodes[i].warning("material '" + materials.order[i] + "' is not used by the base, the set or the stamps");
    node.finish();
    return r;
}

}  // namespace mstamp::scenes
