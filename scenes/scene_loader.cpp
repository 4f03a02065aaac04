// Scene file parsing and validation into SceneDesc records.
#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <set>

#include "core/error.h"
#include "core/io/json_reader.h"
#include "core/selection.h"
#include "scenes/loader_util.h"
#include "scenes/render_loader.h"
#include "scenes/scene_desc.h"

namespace mstamp::scenes {

namespace {

namespace fs = std::filesystem;
using core::JsonNode;

FramesDesc parse_frames(JsonNode node) {
    FramesDesc f;
    if (!node.expect_object()) return f;
    f.start = node.integer("start", 1);
    f.end = node.integer("end", f.start);
    f.fps = node.number("fps", 24.0);
    if (f.end < f.start)
        node.error("frame range is reversed: end " + std::to_string(f.end) + " < start " + std::to_string(f.start));
    if (f.fps <= 0) node.error_at("fps", "must be > 0");
    node.finish();
    return f;
}

InputDesc parse_input(JsonNode node, const std::string& dir) {
    InputDesc in;
    in.where = node.where();
    if (!node.expect_object()) return in;
    in.type = node.choice("type", {"mesh", "particles"}, "particles");
    if (!node.has("type")) node.error("missing key 'type' (mesh or particles)");
    if (auto sim = node.get("simulate")) {
        SimulateDesc s;
        s.kind = sim->choice("kind", {"cloth", "fluid"}, "cloth");
        if (!sim->has("kind")) sim->error("missing key 'kind' (cloth or fluid)");
        s.config = resolve_path(dir, sim->string("config", ""));
        if (s.config.empty()) sim->error("missing key 'config'");
        else check_exists(*sim, "config", s.config);
        s.scale = sim->number("scale", 1.0);
        if (s.scale <= 0) sim->error_at("scale", "must be > 0");
        s.cache = resolve_path(dir, sim->string("cache", "cache/" + fs::path(s.config).stem().string()));
        sim->finish();
        in.path = (fs::path(s.cache) / (s.kind == "cloth" ? "cloth.####.ply" : "water.####.ply")).string();
        in.simulate = s;
        if (node.has("path")) node.error_at("path", "give either 'path' or 'simulate', not both");
        node.get("path");
    } else {
        auto path = node.string("path");
        if (!path) node.error("missing key 'path' (or 'simulate')");
        else in.path = resolve_path(dir, *path);
    }
    node.finish();
    return in;
}

core::ClusterParams parse_cluster(JsonNode node, std::string& radius_px_where) {
    core::ClusterParams p;
    if (!node.expect_object()) return p;
    if (node.has("radius_px")) {
        // In pixels of the render camera (filled in once the render section is read).
        if (node.has("radius"))
            node.error_at("radius_px", "give either 'radius' (scene units) or 'radius_px' (pixels), not both");
        node.get("radius");
        p.radius = node.number("radius_px", p.radius);
        if (p.radius <= 0)
            node.error_at("radius_px", "must be > 0, got " + node.json()["radius_px"].dump());
        radius_px_where = node.where() + "/radius_px";
    } else {
        p.radius = node.number("radius", p.radius);
        if (!node.has("radius")) node.error("missing key 'radius' (or 'radius_px')");
        else if (p.radius <= 0) node.error_at("radius", "must be > 0, got " + node.json()["radius"].dump());
    }
    p.tolerance = node.number("tolerance", p.tolerance);
    if (p.tolerance < 0 || p.tolerance >= 1)
        node.error_at("tolerance", "must be in [0, 1), got " + node.json()["tolerance"].dump());
    p.max_velocity = node.number("max_velocity", p.max_velocity);
    if (!node.has("max_velocity")) node.error("missing key 'max_velocity'");
    else if (p.max_velocity <= 0) node.error_at("max_velocity", "must be > 0, got " + node.json()["max_velocity"].dump());
    p.velocity = node.choice("velocity", {"points", "cluster"}, "points") == "cluster" ? core::VelocityMode::Cluster
                                                                                        : core::VelocityMode::Points;
    p.min_points = node.integer("min_points", 1);
    if (p.min_points < 1) node.error_at("min_points", "must be >= 1");
    p.grace = node.integer("grace", 0);
    if (p.grace < 0) node.error_at("grace", "must be >= 0 frames");
    if (node.has("max_velocity_spread")) {
        const double spread = node.number("max_velocity_spread", 1.0);  // records a non-number
        if (!(std::isfinite(spread) && spread > 0))
            node.error_at("max_velocity_spread",
                          "must be > 0 units/s, got " + node.json()["max_velocity_spread"].dump());
        p.max_velocity_spread = spread;
    }
    node.finish();
    return p;
}

void parse_score(JsonNode score, SelectDesc& s, const std::string& dir) {
    if (!score.expect_object()) return;
    s.score_path = resolve_path(dir, score.string("path", ""));
    if (s.score_path.empty())
        score.error("missing key 'path'");
    else
        check_exists(score, "path", s.score_path);
    s.score_threshold = score.number("threshold", 0.5);
    s.score_exit_threshold = score.number("exit_threshold");
    score.finish();
}

/// Keeps a rule's text and pointer for the layer to parse again when it runs (feature names are
/// checked against the input then); its syntax errors are listed now with the others.
void parse_rule_node(const JsonNode& node, const std::string& file, std::string& json,
                     std::string& pointer) {
    json = node.json().dump();
    pointer = node.pointer();
    try {
        core::parse_rule_json(json, file, pointer);
    } catch (const Error& e) {
        node.record(e.what());
    }
}

SelectDesc parse_select(JsonNode node, const std::string& dir, const std::string& file) {
    SelectDesc s;
    if (node.is_object() && node.has("score")) {
        parse_score(*node.get("score"), s, dir);
        node.finish();
        return s;
    }
    if (!(node.is_object() && node.has("enter"))) {
        parse_rule_node(node, file, s.rule_json, s.rule_pointer);
        return s;
    }
    // Hysteresis: enter by a rule (or a score), stay while the exit rule holds or for `hold`
    // frames.
    JsonNode enter = *node.get("enter");
    if (enter.is_object() && enter.has("score")) {
        parse_score(*enter.get("score"), s, dir);
        enter.finish();
        if (node.has("exit"))
            node.error_at("exit", "a score selection exits by its 'exit_threshold', not by a rule");
    } else {
        parse_rule_node(enter, file, s.rule_json, s.rule_pointer);
    }
    if (auto exit = node.get("exit"); exit && s.score_path.empty())
        parse_rule_node(*exit, file, s.exit_rule_json, s.exit_rule_pointer);
    s.hold = node.integer("hold", 0);
    if (s.hold < 0) node.error_at("hold", "must be >= 0 frames");
    if (!node.has("exit") && !node.has("hold") && !s.score_exit_threshold)
        node.error(
            "'enter' needs 'exit' (a rule), 'hold' (frames) or both; a plain rule needs no "
            "'enter'");
    node.finish();
    return s;
}

BrushDesc parse_brush(const std::string& name, JsonNode node, const std::string& dir) {
    BrushDesc b;
    b.name = name;
    b.where = node.where();
    if (!node.expect_object()) return b;
    if (node.has("procedural") && node.has("path")) node.error("give either 'path' or 'procedural', not both");
    if (node.has("procedural")) {
        node.get("path");
        b.procedural = node.choice("procedural", {"spring", "petal", "leaf"}, "spring");
    } else {
        b.path = resolve_path(dir, node.string("path", ""));
        if (b.path.empty()) node.error("missing key 'path' (or 'procedural')");
        else check_exists(node, "path", b.path);
    }
    if (auto f = node.get("forward")) b.forward = f->as_vec3(glm::vec3(0, 0, 1));
    if (auto u = node.get("up")) b.up = u->as_vec3(glm::vec3(0, 1, 0));
    b.pose_rate = node.number("pose_rate", b.pose_rate);
    if (b.pose_rate <= 0) node.error_at("pose_rate", "must be > 0");
    node.finish();
    return b;
}

ShaderDesc parse_shader(JsonNode node, const std::string& dir) {
    ShaderDesc s;
    s.where = node.where();
    if (!node.expect_object()) return s;
    s.path = resolve_path(dir, node.string("path", ""));
    if (s.path.empty()) node.error("missing key 'path'");
    else check_exists(node, "path", s.path);
    if (auto params = node.get("params")) {
        for (auto& [name, value] : params->members()) {
            const nlohmann::json& j = value.json();
            if (j.is_number()) s.params.push_back({name, j.get<double>()});
            else if (j.is_boolean()) s.params.push_back({name, j.get<bool>()});
            else if (j.is_string()) s.params.push_back({name, j.get<std::string>()});
            else value.error("a shader parameter must be a number, a boolean or a string");
        }
    }
    node.finish();
    return s;
}

LayerDesc parse_layer(JsonNode node, const std::string& dir, const std::string& file) {
    LayerDesc l;
    l.where = node.where();
    if (!node.expect_object()) return l;
    l.name = node.string("name", "");
    if (l.name.empty()) node.error("missing key 'name'");
    if (auto sel = node.get("select")) l.select = parse_select(*sel, dir, file);
    if (auto cl = node.require("cluster")) l.cluster = parse_cluster(*cl, l.radius_px_where);
    if (auto brushes = node.require("brushes"))
        for (auto& [name, b] : brushes->members()) l.brushes.push_back(parse_brush(name, b, dir));
    if (auto sh = node.require("shader")) l.shader = parse_shader(*sh, dir);
    node.finish();
    return l;
}

}  // namespace

SceneDesc load_scene(const std::string& path, const std::vector<std::string>& overrides) {
    core::JsonDocument doc = core::JsonDocument::from_file(path);
    for (const std::string& o : overrides) {
        const size_t eq = o.find('=');
        if (eq == std::string::npos) throw Error("--set " + o, "must be POINTER=VALUE (e.g. /render/samples=4)");
        doc.set(o.substr(0, eq), o.substr(eq + 1), "--set " + o);
    }
    JsonNode root = doc.root();
    SceneDesc scene;
    scene.path = path;
    scene.overrides = overrides;
    scene.dir = fs::absolute(path).parent_path().string();
    if (!root.is_object()) {
        root.error("a scene must be a JSON object");
        doc.throw_if_errors();
    }
    const std::string format = root.string("format", "");
    if (format != "mstamp.scene/1")
        root.error_at("format", "must be \"mstamp.scene/1\", got \"" + format + "\"");
    if (auto frames = root.require("frames")) scene.frames = parse_frames(*frames);
    if (auto input = root.require("input")) scene.input = parse_input(*input, scene.dir);
    if (auto layers = root.require("layers")) {
        std::set<std::string> names;
        for (JsonNode l : layers->elements()) {
            scene.layers.push_back(parse_layer(l, scene.dir, path));
            if (!names.insert(scene.layers.back().name).second)
                l.error_at("name", "duplicate layer name '" + scene.layers.back().name + "'");
        }
    }
    if (auto render = root.get("render"))
        scene.render = parse_render(
            *render, scene.dir, fs::path(path).stem().string(), scene.input.type,
            scene.input.simulate
                ? (fs::path(scene.input.simulate->cache) / "colliders.####.ply").string()
                : std::string());
    root.finish();
    doc.throw_if_errors();
    for (LayerDesc& layer : scene.layers) {
        if (layer.radius_px_where.empty()) continue;
        if (!scene.render)
            throw Error(layer.radius_px_where,
                        "a radius in pixels needs the scene's render camera (a 'render' section "
                        "with 'camera' and 'resolution')");
        layer.cluster.screen = screen_camera(*scene.render, scene.frames.start, scene.frames.end);
    }
    scene.warnings = doc.warnings();
    return scene;
}

core::ScreenCamera screen_camera(const RenderDesc& render, int first, int last) {
    const render::CameraAnimation animation(render.camera);
    core::ScreenCamera cam;
    cam.image_height = render.height;
    cam.first_frame = first;
    for (int f = first; f <= std::max(first, last); ++f) {
        const render::CameraDesc c = animation.at(double(f));
        core::ScreenCamera::Pose pose;
        pose.position = glm::dvec3(c.position);
        pose.forward = glm::normalize(glm::dvec3(c.look_at) - glm::dvec3(c.position));
        pose.fov_degrees = double(c.fov_degrees);
        cam.poses.push_back(pose);
    }
    return cam;
}

}  // namespace mstamp::scenes
