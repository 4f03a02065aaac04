// Parsing and validation of the simulators' JSON configs; every key is consumed or rejected.
#include "tools/sim/sim_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/io/gltf_asset.h"
#include "core/io/gltf_pose.h"
#include "tools/sim/collider_motion.h"

namespace mstamp::sim {
namespace {

using json = nlohmann::json;

/// A JSON object being read: remembers its location and which keys were consumed.
class Reader {
  public:
    Reader(const json& j, std::string file, std::string pointer)
        : m_json(j), m_file(std::move(file)), m_pointer(std::move(pointer)) {
        if (!m_json.is_object()) fail_here("expected an object");
    }

    const std::string& file() const { return m_file; }
    std::string at(const std::string& key) const { return m_file + ":" + m_pointer + "/" + key; }
    [[noreturn]] void fail(const std::string& key, const std::string& message) const {
        throw Error(at(key), message);
    }
    [[noreturn]] void fail_here(const std::string& message) const {
        throw Error(m_file + ":" + (m_pointer.empty() ? "/" : m_pointer), message);
    }

    bool has(const std::string& key) const { return m_json.contains(key); }

    const json* find(const std::string& key) {
        m_used.insert(key);
        auto it = m_json.find(key);
        return it == m_json.end() ? nullptr : &*it;
    }

    double number(const std::string& key, double fallback) {
        const json* j = find(key);
        if (!j) return fallback;
        if (!j->is_number()) fail(key, "expected a number, got " + j->dump());
        const double d = j->get<double>();
        if (!std::isfinite(d)) fail(key, "must be finite");
        return d;
    }
    double positive(const std::string& key, double fallback) {
        const double d = number(key, fallback);
        if (!(d > 0)) fail(key, "must be > 0, got " + format(d));
        return d;
    }
    double non_negative(const std::string& key, double fallback) {
        const double d = number(key, fallback);
        if (d < 0) fail(key, "must be >= 0, got " + format(d));
        return d;
    }
    double required_positive(const std::string& key) {
        if (!has(key)) fail(key, "missing");
        return positive(key, 1.0);
    }
    int integer(const std::string& key, int fallback, int min, int max) {
        const json* j = find(key);
        if (!j) return fallback;
        if (!j->is_number_integer()) fail(key, "expected an integer, got " + j->dump());
        const int64_t i = j->get<int64_t>();
        if (i < min || i > max)
            fail(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) +
                          "], got " + std::to_string(i));
        return int(i);
    }
    std::string string(const std::string& key, const std::string& fallback) {
        const json* j = find(key);
        if (!j) return fallback;
        if (!j->is_string()) fail(key, "expected a string, got " + j->dump());
        return j->get<std::string>();
    }
    glm::vec3 vec3(const std::string& key, const glm::vec3& fallback) {
        const json* j = find(key);
        if (!j) return fallback;
        if (!j->is_array() || j->size() != 3) fail(key, "expected [x, y, z], got " + j->dump());
        glm::vec3 v;
        for (int i = 0; i < 3; ++i) {
            if (!(*j)[size_t(i)].is_number()) fail(key, "expected [x, y, z], got " + j->dump());
            v[i] = (*j)[size_t(i)].get<float>();
            if (!std::isfinite(v[i])) fail(key, "must be finite");
        }
        return v;
    }
    glm::vec3 required_vec3(const std::string& key) {
        if (!has(key)) fail(key, "missing");
        return vec3(key, glm::vec3(0.0f));
    }
    glm::vec3 direction(const std::string& key, const glm::vec3& fallback) {
        const glm::vec3 v = vec3(key, fallback);
        if (glm::length(v) < 1e-8f) fail(key, "must be a non-zero direction");
        return glm::normalize(v);
    }
    /// The object under `key`; an absent key reads as an empty object.
    Reader object(const std::string& key) {
        const json* j = find(key);
        static const json empty = json::object();
        return Reader(j ? *j : empty, m_file, m_pointer + "/" + key);
    }
    /// The objects of the array under `key` (absent = none).
    std::vector<Reader> array(const std::string& key) {
        std::vector<Reader> out;
        const json* j = find(key);
        if (!j) return out;
        if (!j->is_array()) fail(key, "expected an array, got " + j->dump());
        for (size_t i = 0; i < j->size(); ++i)
            out.emplace_back((*j)[i], m_file, m_pointer + "/" + key + "/" + std::to_string(i));
        return out;
    }

    /// Throws for the first key nobody read.
    void finish() const {
        for (auto it = m_json.begin(); it != m_json.end(); ++it)
            if (!m_used.count(it.key())) fail(it.key(), "unknown key");
    }

    static std::string format(double d) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", d);
        return buf;
    }

  private:
    const json& m_json;
    std::string m_file;
    std::string m_pointer;
    std::set<std::string> m_used;
};

json parse_json(const std::string& text, const std::string& where) {
    try {
        return json::parse(text);
    } catch (const json::exception& e) {  // syntax, or a number out of range (1e400)
        throw Error(where, std::string("invalid JSON: ") + e.what());
    }
}

std::string stem_of(const std::string& where) {
    return std::filesystem::path(where).stem().string();
}

void read_type(Reader& root, const std::string& expected) {
    if (!root.has("type")) root.fail("type", "missing (\"cloth\" or \"fluid\")");
    const std::string type = root.string("type", "");
    if (type != "cloth" && type != "fluid")
        root.fail("type", "unknown scenario type '" + type + "' (expected \"cloth\" or \"fluid\")");
    if (type != expected)
        root.fail("type", "is '" + type + "', this command simulates " + expected);
}

/// Assets loaded for `attach`, shared by the colliders of one config.
using PoserCache = std::map<std::string, std::shared_ptr<const core::GltfPoser>>;

/// A rotation of `angle` degrees about `axis` (unit).
glm::quat rotation_degrees(const glm::vec3& axis, double angle) {
    return glm::angleAxis(float(angle * M_PI / 180.0), axis);
}

/// The keys of a keyed collider: {"t", "center" (the configured centre), "axis" ([0, 1, 0]),
/// "angle" (degrees, 0)}, times strictly increasing.
std::shared_ptr<ColliderMotion> read_keys(Reader& r, const glm::vec3& rest_center) {
    auto motion = std::make_shared<ColliderMotion>();
    const std::string interpolation = r.string("interpolation", "linear");
    if (interpolation == "smooth")
        motion->interpolation = KeyInterpolation::Smooth;
    else if (interpolation != "linear")
        r.fail("interpolation",
               "unknown interpolation '" + interpolation + "' (expected linear or smooth)");
    std::vector<Reader> keys = r.array("keys");
    if (keys.empty()) r.fail("keys", "expected at least one key");
    for (Reader& k : keys) {
        ColliderKey key;
        if (!k.has("t")) k.fail("t", "missing");
        key.time_seconds = k.non_negative("t", 0.0);
        if (!motion->keys.empty() && key.time_seconds <= motion->keys.back().time_seconds)
            k.fail("t", "must be after the previous key's time");
        key.center = k.vec3("center", rest_center);
        const glm::vec3 axis = k.direction("axis", glm::vec3(0, 1, 0));
        key.rotation = rotation_degrees(axis, k.number("angle", 0.0));
        k.finish();
        motion->keys.push_back(key);
    }
    return motion;
}

/// An attachment to a glTF node: {"gltf" (path relative to the config), "clip", "node",
/// "loop" (true), "offset" (seconds of clip time added, 0)}.
std::shared_ptr<ColliderMotion> read_attach(Reader& parent, PoserCache& posers,
                                            const std::string& key = "attach") {
    Reader r = parent.object(key);
    auto motion = std::make_shared<ColliderMotion>();
    if (!r.has("gltf")) r.fail("gltf", "missing");
    const std::string file = r.string("gltf", "");
    const std::filesystem::path path =
        std::filesystem::path(r.file()).parent_path() / std::filesystem::path(file);
    auto& poser = posers[path.string()];
    if (!poser) {
        if (!std::filesystem::exists(path)) r.fail("gltf", "no such file '" + path.string() + "'");
        try {
            poser = std::make_shared<const core::GltfPoser>(
                std::make_shared<const core::GltfAsset>(core::load_gltf(path.string())));
        } catch (const Error& e) {
            r.fail("gltf", std::string("while loading it: ") + e.what());
        }
    }
    motion->poser = poser;
    const core::GltfAsset& asset = poser->asset();
    if (!r.has("clip")) r.fail("clip", "missing (clips: " + asset.clip_list() + ")");
    const std::string clip = r.string("clip", "");
    for (size_t a = 0; a < asset.animations.size(); ++a)
        if (asset.animations[a].name == clip) motion->animation = int(a);
    if (motion->animation < 0)
        r.fail("clip", "no clip '" + clip + "' in " + file + " (clips: " + asset.clip_list() + ")");
    if (!r.has("node")) r.fail("node", "missing");
    const std::string node = r.string("node", "");
    std::string names;
    for (size_t n = 0; n < asset.nodes.size(); ++n) {
        if (asset.nodes[n].name == node && motion->node < 0) motion->node = int(n);
        names += (names.empty() ? "" : ", ") + asset.nodes[n].name;
    }
    if (motion->node < 0)
        r.fail("node", "no node '" + node + "' in " + file + " (nodes: " + names + ")");
    const json* loop = r.find("loop");
    if (loop) {
        if (!loop->is_boolean()) r.fail("loop", "expected true or false, got " + loop->dump());
        motion->is_looping = loop->get<bool>();
    }
    motion->clip_offset_seconds = r.number("offset", 0.0);
    r.finish();
    return motion;
}

/// One collider; `fastest` grows to the fastest speed a moving one reaches.
Collider read_collider(Reader& r, PoserCache& posers, float& fastest) {
    if (!r.has("type")) r.fail("type", "missing (plane, sphere, capsule, box or bump)");
    const std::string type = r.string("type", "");
    Collider c;
    float reach = 0.0f;  // how far the shape extends from its centre
    if (type == "plane") {
        c.type = ColliderType::Plane;
        c.center = r.vec3("point", glm::vec3(0.0f));
        c.normal = r.direction("normal", glm::vec3(0, 1, 0));
    } else if (type == "sphere") {
        c.type = ColliderType::Sphere;
        c.center = r.required_vec3("center");
        c.radius = float(r.required_positive("radius"));
        reach = c.radius;
    } else if (type == "capsule") {
        c.type = ColliderType::Capsule;
        const glm::vec3 a = r.required_vec3("a");
        const glm::vec3 b = r.required_vec3("b");
        if (glm::length(b - a) < 1e-6f) r.fail("b", "must differ from a (use a sphere)");
        c.center = 0.5f * (a + b);
        c.normal = glm::normalize(b - a);
        c.half_length = 0.5f * glm::length(b - a);
        c.radius = float(r.required_positive("radius"));
        reach = c.half_length + c.radius;
    } else if (type == "box") {
        c.type = ColliderType::Box;
        c.center = r.required_vec3("center");
        const glm::vec3 size = r.required_vec3("size");
        if (!(size.x > 0 && size.y > 0 && size.z > 0)) r.fail("size", "every extent must be > 0");
        c.half_size = 0.5f * size;
        reach = glm::length(c.half_size);
    } else if (type == "bump") {
        const glm::vec3 base = r.required_vec3("base");
        const float height = float(r.required_positive("height"));
        const float width = float(r.required_positive("width"));
        const glm::vec3 axis = r.direction("axis", glm::vec3(0, 0, 1));
        if (std::abs(axis.y) > 1e-4f) r.fail("axis", "must be horizontal (y = 0)");
        c = make_bump(base, height, width, axis);
    } else {
        r.fail("type", "unknown collider type '" + type +
                           "' (expected plane, sphere, capsule, box or bump)");
    }
    c.friction = float(r.non_negative("friction", 0.0));
    const bool has_keys = r.has("keys"), has_attach = r.has("attach");
    if (has_keys || has_attach || r.has("interpolation")) {
        const std::string what = has_attach ? "attach" : has_keys ? "keys" : "interpolation";
        if (c.type == ColliderType::Plane || c.type == ColliderType::Bump)
            r.fail(what, "only sphere, capsule and box colliders can move");
        if (has_keys && has_attach) r.fail("attach", "give keys or attach, not both");
        if (has_attach && r.has("interpolation")) r.fail("interpolation", "applies to keys only");
    }
    if (r.has("pivot") && !has_keys) r.fail("pivot", "applies to keyed colliders only");
    if (has_keys || r.has("interpolation")) {
        // The keys place and turn the shape about its pivot (default: its centre), so that
        // several colliders with the same keys and pivot move as one rigid body.
        const glm::vec3 pivot = r.vec3("pivot", c.center);
        c.motion = read_keys(r, pivot);
        c.center -= pivot;
        reach += glm::length(c.center);
    } else if (has_attach) {
        c.motion = read_attach(r, posers);
        reach += glm::length(c.center);
    }
    if (c.motion) fastest = std::max(fastest, c.motion->max_speed(reach));
    r.finish();
    return c;
}

/// Reads the keys common to both solvers; max_speed stays 0 when absent (the caller derives it).
/// Returns the fastest speed of a moving collider (0 when none moves).
float read_common(Reader& root, SolverSettings& s, const std::string& where) {
    s.where = where;
    s.name = root.string("name", stem_of(where));
    if (!root.has("frames")) root.fail("frames", "missing");
    s.frames = root.integer("frames", 1, 1, 1000000);
    s.fps = root.positive("fps", 24.0);
    const json* seed = root.find("seed");
    if (seed) {
        if (!seed->is_number_integer() || seed->get<int64_t>() < 0)
            root.fail("seed", "expected a non-negative integer, got " + seed->dump());
        s.seed = seed->get<uint64_t>();
    }
    Reader solver = root.object("solver");
    s.substeps = solver.integer("substeps", s.substeps, 1, 10000);
    s.iterations = solver.integer("iterations", s.iterations, 1, 1000);
    s.gravity = solver.vec3("gravity", s.gravity);
    s.damping = float(solver.non_negative("damping", s.damping));
    s.max_speed = float(solver.positive("max_speed", 1.0));
    if (!solver.has("max_speed")) s.max_speed = 0.0f;  // filled from the scene's speeds
    solver.finish();
    PoserCache posers;
    float fastest = 0.0f;
    for (Reader& c : root.array("colliders"))
        s.colliders.push_back(read_collider(c, posers, fastest));
    return fastest;
}

/// A default instability threshold: ten times the fastest speed the scene can reach by
/// falling through its height plus the speeds it is given.
float default_max_speed(const SolverSettings& s, float height, float given_speed) {
    return 10.0f *
           (given_speed + std::sqrt(2.0f * glm::length(s.gravity) * std::max(height, 0.0f)) + 1.0f);
}

}  // namespace

std::string scenario_type(const std::string& path) {
    const json j = parse_json(core::read_file(path), path);
    if (!j.is_object()) throw Error(path + ":/", "expected an object");
    if (!j.contains("type")) throw Error(path + ":/type", "missing (\"cloth\" or \"fluid\")");
    if (!j["type"].is_string())
        throw Error(path + ":/type", "expected a string, got " + j["type"].dump());
    const std::string type = j["type"].get<std::string>();
    if (type != "cloth" && type != "fluid")
        throw Error(path + ":/type",
                    "unknown scenario type '" + type + "' (expected \"cloth\" or \"fluid\")");
    return type;
}

ClothConfig parse_cloth_config(const std::string& text, const std::string& where) {
    const json j = parse_json(text, where);
    Reader root(j, where, "");
    read_type(root, "cloth");
    ClothConfig c;
    const float collider_speed = read_common(root, c.solver, where);
    Reader cloth = root.object("cloth");
    if (const json* grid = cloth.find("grid")) {
        if (!grid->is_array() || grid->size() != 2 || !(*grid)[0].is_number_integer() ||
            !(*grid)[1].is_number_integer())
            cloth.fail("grid", "expected [nx, ny] vertex counts, got " + grid->dump());
        const int64_t nx = (*grid)[0].get<int64_t>(), ny = (*grid)[1].get<int64_t>();
        if (nx < 2 || ny < 2 || nx > 4096 || ny > 4096)
            cloth.fail("grid", "vertex counts must be in [2, 4096], got " + grid->dump());
        c.grid = {int(nx), int(ny)};
    }
    if (cloth.has("shirt")) {
        for (const char* key : {"corner", "u", "v", "tube"})
            if (cloth.has(key)) cloth.fail(key, "a shirt has no corner, u, v or tube");
        Reader shirt = cloth.object("shirt");
        ClothShirt s;
        s.center = shirt.required_vec3("center");
        const json* radius = shirt.find("radius");
        if (!radius) shirt.fail("radius", "missing");
        if (!radius->is_array() || radius->size() != 2 || !(*radius)[0].is_number() ||
            !(*radius)[1].is_number() || !((*radius)[0].get<double>() > 0) ||
            !((*radius)[1].get<double>() > 0))
            shirt.fail("radius", "expected [half width, half depth] > 0, got " + radius->dump());
        s.radius = {(*radius)[0].get<float>(), (*radius)[1].get<float>()};
        s.height = float(shirt.required_positive("height"));
        s.shoulder = float(shirt.positive("shoulder", s.radius.x));
        if (s.shoulder < s.radius.x)
            shirt.fail("shoulder", "must be at least the half width " +
                                       std::to_string(s.radius.x));
        s.neck = float(shirt.positive("neck", 0.6 * double(std::min(s.radius.x, s.radius.y))));
        if (s.neck >= std::min(s.radius.x, s.radius.y))
            shirt.fail("neck", "must be less than the body's half width and half depth");
        s.yoke = float(shirt.positive("yoke", s.yoke));
        s.armhole = float(shirt.positive("armhole", 0.3 * double(s.height)));
        if (s.armhole >= s.height) shirt.fail("armhole", "must be less than the height");
        Reader sleeve = shirt.object("sleeve");
        s.sleeve_length = float(sleeve.required_positive("length"));
        s.sleeve_radius = float(sleeve.required_positive("radius"));
        if (s.sleeve_radius >= s.radius.y)
            sleeve.fail("radius", "must be less than the body's half depth");
        s.sleeve_angle = float(sleeve.non_negative("angle", s.sleeve_angle));
        if (s.sleeve_angle > 90.0f) sleeve.fail("angle", "must be in [0, 90] degrees");
        sleeve.finish();
        shirt.finish();
        if (c.grid.x < 8 || c.grid.x % 2 != 0)
            cloth.fail("grid", "a shirt needs an even vertex count around, at least 8");
        if (c.grid.y < 6) cloth.fail("grid", "a shirt needs at least 6 rows");
        c.shirt = s;
    }
    if (cloth.has("tube")) {
        for (const char* key : {"corner", "u", "v"})
            if (cloth.has(key)) cloth.fail(key, "a tube has no corner, u or v");
        Reader tube = cloth.object("tube");
        ClothTube t;
        t.center = tube.required_vec3("center");
        t.radius = float(tube.required_positive("radius"));
        t.height = float(tube.required_positive("height"));
        tube.finish();
        if (c.grid.x < 4 || c.grid.x % 2 != 0)
            cloth.fail("grid", "a tube needs an even vertex count around, at least 4");
        c.tube = t;
    }
    c.corner = cloth.vec3("corner", c.corner);
    c.u = cloth.vec3("u", c.u);
    c.v = cloth.vec3("v", c.v);
    if (glm::length(glm::cross(c.u, c.v)) < 1e-8f) cloth.fail("v", "u and v must span a rectangle");
    c.density = float(cloth.positive("density", c.density));
    c.stretch_compliance = float(cloth.non_negative("stretch_compliance", c.stretch_compliance));
    c.shear_compliance = float(cloth.non_negative("shear_compliance", c.shear_compliance));
    c.bend_compliance = float(cloth.non_negative("bend_compliance", c.bend_compliance));
    c.thickness = float(cloth.non_negative("thickness", c.thickness));
    c.jitter = float(cloth.non_negative("jitter", c.jitter));
    c.velocity = cloth.vec3("velocity", c.velocity);
    cloth.finish();
    float handle_speed = 0.0f;
    PoserCache posers;
    for (Reader& h : root.array("handles")) {
        ClothHandle handle;
        if (const json* j_uv = h.find("uv")) {
            if (!j_uv->is_array() || j_uv->size() != 2 || !(*j_uv)[0].is_number() ||
                !(*j_uv)[1].is_number())
                h.fail("uv", "expected [u, v] in [0, 1], got " + j_uv->dump());
            handle.uv = {(*j_uv)[0].get<float>(), (*j_uv)[1].get<float>()};
            if (handle.uv.x < 0 || handle.uv.x > 1 || handle.uv.y < 0 || handle.uv.y > 1)
                h.fail("uv", "must lie in [0, 1]², got " + j_uv->dump());
        } else {
            h.fail("uv", "missing");
        }
        if (h.has("follow")) {
            for (const char* key : {"axis", "amplitude", "frequency", "phase"})
                if (h.has(key)) h.fail(key, "a handle that follows a node has no sine path");
            handle.follow = read_attach(h, posers, "follow");
            // Its speed: the node's, at the distance of the vertex from the node.
            const glm::vec3 rest = c.tube ? c.tube->center : c.shirt ? c.shirt->center : c.corner;
            const float size = c.tube    ? c.tube->radius + c.tube->height
                               : c.shirt ? c.shirt->shoulder + c.shirt->height + c.shirt->yoke
                                         : 0.0f;
            handle_speed = std::max(
                handle_speed, handle.follow->max_speed(
                                  glm::length(rest - handle.follow->frame_at(0.0).translation) +
                                  glm::length(c.u) + glm::length(c.v) + size));
        }
        handle.axis = h.direction("axis", handle.axis);
        handle.amplitude = float(h.non_negative("amplitude", 0.0));
        handle.frequency = float(h.non_negative("frequency", 0.0));
        handle.phase = float(h.number("phase", 0.0));
        h.finish();
        handle_speed =
            std::max(handle_speed, handle.amplitude * 2.0f * float(M_PI) * handle.frequency);
        c.handles.push_back(handle);
    }
    root.finish();
    if (c.solver.max_speed == 0.0f) {
        const float extent =
            c.tube    ? c.tube->height + c.tube->center.y
            : c.shirt ? c.shirt->height + c.shirt->yoke + c.shirt->center.y
                      : glm::length(c.u) + glm::length(c.v) + std::abs(c.corner.y);
        c.solver.max_speed = default_max_speed(
            c.solver, extent, std::max(handle_speed + glm::length(c.velocity), collider_speed));
    }
    return c;
}

FluidConfig parse_fluid_config(const std::string& text, const std::string& where) {
    const json j = parse_json(text, where);
    Reader root(j, where, "");
    read_type(root, "fluid");
    FluidConfig c;
    const float collider_speed = read_common(root, c.solver, where);
    Reader fluid = root.object("fluid");
    if (!fluid.has("spacing")) fluid.fail("spacing", "missing");
    c.spacing = float(fluid.positive("spacing", c.spacing));
    c.viscosity = float(fluid.non_negative("viscosity", c.viscosity));
    c.relaxation = float(fluid.positive("relaxation", c.relaxation));
    c.artificial_pressure = float(fluid.non_negative("artificial_pressure", c.artificial_pressure));
    c.vorticity = float(fluid.non_negative("vorticity", c.vorticity));
    c.jitter = float(fluid.non_negative("jitter", c.jitter));
    if (c.jitter > 0.25f) fluid.fail("jitter", "must be <= 0.25 spacings");
    fluid.finish();

    Reader domain = root.object("domain");
    c.domain_min = domain.required_vec3("min");
    c.domain_max = domain.required_vec3("max");
    const glm::vec3 extent = c.domain_max - c.domain_min;
    if (!(extent.x > 2 * c.spacing && extent.y > 2 * c.spacing && extent.z > 2 * c.spacing))
        domain.fail("max", "the domain must be larger than two spacings along every axis");
    domain.finish();

    float given_speed = 0.0f;
    for (Reader& b : root.array("blocks")) {
        FluidBlock block;
        block.min = b.required_vec3("min");
        block.max = b.required_vec3("max");
        if (!(block.max.x > block.min.x && block.max.y > block.min.y && block.max.z > block.min.z))
            b.fail("max", "must exceed min along every axis");
        block.velocity = b.vec3("velocity", block.velocity);
        b.finish();
        given_speed = std::max(given_speed, glm::length(block.velocity));
        c.blocks.push_back(block);
    }
    for (Reader& e : root.array("emitters")) {
        if (!e.has("type")) e.fail("type", "missing (\"jet\")");
        const std::string type = e.string("type", "");
        if (type != "jet") e.fail("type", "unknown emitter type '" + type + "' (expected \"jet\")");
        JetEmitter jet;
        jet.position = e.required_vec3("position");
        jet.direction = e.direction("direction", jet.direction);
        jet.speed = float(e.required_positive("speed"));
        jet.radius = float(e.required_positive("radius"));
        jet.start = e.non_negative("start", 0.0);
        jet.end = e.positive("end", double(c.solver.frames) / c.solver.fps);
        if (jet.end <= jet.start) e.fail("end", "must be after start");
        e.finish();
        given_speed = std::max(given_speed, jet.speed);
        c.emitters.push_back(jet);
    }
    root.finish();
    if (c.solver.max_speed == 0.0f)
        c.solver.max_speed =
            default_max_speed(c.solver, extent.y, std::max(given_speed, collider_speed));
    return c;
}

ClothConfig load_cloth_config(const std::string& path) {
    return parse_cloth_config(core::read_file(path), path);
}

FluidConfig load_fluid_config(const std::string& path) {
    return parse_fluid_config(core::read_file(path), path);
}

void apply_scale(ClothConfig& config, double scale) {
    MSTAMP_CHECK(scale > 0);
    for (int a = 0; a < 2; ++a) {
        if (a == 0 && (config.tube || config.shirt)) {
            // Around a tube or a shirt the cells are the vertices (it wraps); their count stays even.
            config.grid.x = std::max(config.shirt ? 8 : 4,
                                     2 * int(std::lround(double(config.grid.x) * scale / 2.0)));
            continue;
        }
        if (a == 1 && config.shirt) {
            config.grid.y = std::max(6, int(std::lround(double(config.grid.y - 1) * scale)) + 1);
            continue;
        }
        config.grid[a] = std::max(3, int(std::lround(double(config.grid[a] - 1) * scale)) + 1);
    }
}

void apply_scale(FluidConfig& config, double scale) {
    MSTAMP_CHECK(scale > 0);
    config.spacing = float(double(config.spacing) / scale);
}

}  // namespace mstamp::sim
