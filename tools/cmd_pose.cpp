// mstamp pose: writes one posed brush mesh (PLY or OBJ) for inspection.
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/frame.h"
#include "core/io/obj_io.h"
#include "core/io/ply_io.h"
#include "stamps/brush.h"
#include "tools/commands.h"

namespace mstamp::tools {

const char* const kPoseHelp =
    "usage: mstamp pose BRUSH CLIP TIME --out pose.ply|pose.obj [--mode loop|once|pingpong|hold]\n"
    "                   [--hold SECONDS] [--params name=value,...] [--rate POSES_PER_SECOND]\n\n"
    "Poses BRUSH (a .gltf/.glb file, or spring, petal, leaf) with clip CLIP ('-' for none: the\n"
    "rest pose, or a procedural brush) at TIME seconds, quantised to the pose rate (default\n"
    "48 per second) as the pose cache does, and writes the mesh in the brush's space.\n"
    "--mode hold freezes the clip at --hold SECONDS whatever TIME is.\n"
    "--params sets parameters: on every brush the deformers stretch, taper, twist, bend and\n"
    "bend_axis (scenes/shaders/README.md gives the formulas), quantised as the pose cache does;\n"
    "spring also coils, petal/leaf also curl. An unknown name lists the brush's parameters.\n";

namespace {

core::Playback playback(Args& args) {
    const std::string mode = args.get("mode").value_or("loop");
    const std::optional<double> hold = args.number("hold");
    if (hold && mode != "hold") args.fail("--hold needs --mode hold");
    if (mode == "loop") return {core::PlayMode::Loop};
    if (mode == "once") return {core::PlayMode::Once};
    if (mode == "pingpong") return {core::PlayMode::PingPong};
    if (mode == "hold") {
        if (!hold) args.fail("--mode hold needs --hold SECONDS");
        return {core::PlayMode::Hold, *hold};
    }
    args.fail("--mode must be loop, once, pingpong or hold, got '" + mode + "'");
}

std::map<std::string, double> parse_params(Args& args) {
    std::map<std::string, double> out;
    const std::optional<std::string> text = args.get("params");
    if (!text) return out;
    std::stringstream ss(*text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        const size_t eq = item.find('=');
        if (eq == std::string::npos || eq == 0)
            args.fail("--params expects name=value,..., got '" + item + "'");
        try {
            size_t used = 0;
            const double v = std::stod(item.substr(eq + 1), &used);
            if (used != item.size() - eq - 1) throw std::invalid_argument(item);
            out[item.substr(0, eq)] = v;
        } catch (const std::logic_error&) {
            args.fail("--params: '" + item + "' is not name=number");
        }
    }
    return out;
}

}  // namespace

int run_pose(Args& args) {
    const std::string spec = args.positional(0, "BRUSH");
    const std::string clip = args.positional(1, "CLIP");
    const std::string time_text = args.positional(2, "TIME");
    const std::string out = args.require("out");
    const core::Playback play = playback(args);
    const std::map<std::string, double> named = parse_params(args);
    const std::optional<double> rate = args.number("rate");
    args.finish(3);
    double time = 0;
    try {
        size_t used = 0;
        time = std::stod(time_text, &used);
        if (used != time_text.size() || !std::isfinite(time))
            throw std::invalid_argument(time_text);
    } catch (const std::logic_error&) {
        args.fail("TIME must be a number of seconds, got '" + time_text + "'");
    }
    const std::string ext = std::filesystem::path(out).extension().string();
    if (ext != ".ply" && ext != ".obj")
        args.fail("--out must end in .ply or .obj, got '" + out + "'");

    std::unique_ptr<stamps::Brush> brush = stamps::open_brush(spec);
    if (rate) brush->set_pose_rate(*rate);
    const int clip_index = clip == "-" ? -1 : brush->clip_index(clip);
    const stamps::PoseKey key = brush->key(clip_index, time, play, brush->param_values(named));
    const core::Mesh mesh = brush->pose(key);
    if (ext == ".ply") {
        core::Frame f;
        f.positions = mesh.positions;
        f.normals = mesh.normals;
        f.triangles = mesh.triangles;
        core::write_ply(out, f);
    } else {
        const std::string text =
            core::encode_obj(mesh, "mstamp pose " + brush->name() + " " + clip + " " + time_text);
        core::write_file_atomically(out, [&](std::ostream& os) { os << text; });
    }
    std::printf("%s %s at %.6g s (clip time %.6g s): %zu vertices, %zu triangles -> %s\n",
                brush->name().c_str(), clip.c_str(), time, brush->key_time(key),
                mesh.positions.size(), mesh.triangles.size(), out.c_str());
    return 0;
}

}  // namespace mstamp::tools
