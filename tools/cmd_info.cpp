// mstamp info: describes what a file or file pattern holds.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/io/frame_pattern.h"
#include "core/io/gltf_asset.h"
#include "core/io/gltf_source.h"
#include "core/read_ahead.h"
#include "core/io/sequence.h"
#include "core/io/tracks_io.h"
#include "core/io/vdb_points.h"
#include "core/atomic_file.h"
#include "core/cluster/cluster_sequence.h"
#include "stamps/stamps_io.h"
#include "stamps/gltf_brush.h"
#include "render/image_io.h"
#include "tools/commands.h"

namespace mstamp::tools {

const char* const kInfoHelp =
    "usage: mstamp info FILE|PATTERN\n\n"
    "Describes a PLY/OBJ/VDB frame or a sequence named by a pattern (water.####.ply or\n"
    "water.%04d.ply): frame range, missing frames, point and face counts, channels and\n"
    "attributes with their ranges over the sequence, and bounds. For .vdb files, also the\n"
    "grids the first file holds (points are read from its first PointDataGrid). For a glTF\n"
    "asset (.gltf/.glb): meshes, skins, morph targets, materials, animation clips with their\n"
    "durations, and the brush frame (rest-pose bounding centre and radius, forward and up\n"
    "axes). For an EXR image: resolution, channels with their value ranges, and metadata.\n"
    "For tracks.json: frames, parameters, clusters, births, deaths, splits, merges, radii.\n"
    "For stamps.json: frames, stamp instances, layers, brushes and clips.\n";

namespace {

struct Range {
    double min = std::numeric_limits<double>::infinity();
    double max = -std::numeric_limits<double>::infinity();
    void add(double v) {
        min = std::min(min, v);
        max = std::max(max, v);
    }
};

void print_range(const char* name, const Range& r) {
    std::printf("    %-16s %12.6g .. %-12.6g\n", name, r.min, r.max);
}

int info_sequence(const std::string& path) {
    core::Sequence seq = core::Sequence::open(path);
    const std::vector<int> missing = seq.missing_frames();
    if (!missing.empty()) {
        std::string list;
        for (size_t i = 0; i < missing.size() && i < 10; ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
        if (missing.size() > 10) list += ", ...";
        throw Error(seq.where(missing.front()), std::to_string(missing.size()) +
                                                    " frame(s) missing from the sequence: " + list);
    }
    size_t min_points = std::numeric_limits<size_t>::max(), max_points = 0;
    size_t min_faces = std::numeric_limits<size_t>::max(), max_faces = 0;
    std::map<std::string, Range> channels;
    std::vector<std::string> order;
    // Each frame's ranges are found locally and merged once per channel: a map look-up per
    // value would cost more than reading the file.
    auto merge = [&](const std::string& name, const Range& r) {
        auto [it, inserted] = channels.try_emplace(name);
        if (inserted) order.push_back(name);
        it->second.min = std::min(it->second.min, r.min);
        it->second.max = std::max(it->second.max, r.max);
    };
    core::Bounds bounds;
    core::Frame first;
    // Frames are read a few ahead on another thread while this one sums up the last; each
    // goes back to be refilled once summed up.
    core::Recycler<core::Frame> spent(2);
    core::ReadAhead<core::Frame> frames(seq.first_frame(), seq.last_frame(), 2,
                                        [&](int f) { return seq.read_raw(f, spent.take()); });
    for (int f = seq.first_frame(); f <= seq.last_frame(); ++f) {
        core::Frame frame = frames.next();
        if (f == seq.first_frame()) first = frame;
        min_points = std::min(min_points, frame.size());
        max_points = std::max(max_points, frame.size());
        min_faces = std::min(min_faces, frame.triangles.size());
        max_faces = std::max(max_faces, frame.triangles.size());
        for (const glm::vec3& p : frame.positions) bounds.extend(p);
        if (!frame.velocities.empty()) {
            // |v| = sqrt(v.v) rounds monotonically, so the range of v.v gives the speed's.
            float lo = std::numeric_limits<float>::infinity(), hi = -lo;
            for (const glm::vec3& v : frame.velocities) {
                const float d = glm::dot(v, v);
                lo = std::min(lo, d);
                hi = std::max(hi, d);
            }
            merge("speed", {double(std::sqrt(lo)), double(std::sqrt(hi))});
        }
        if (!frame.ids.empty()) {
            const auto [lo, hi] = std::minmax_element(frame.ids.begin(), frame.ids.end());
            merge("id", {double(*lo), double(*hi)});
        }
        for (const core::Attribute& a : frame.attributes) {
            if (a.values.empty()) continue;
            Range r;
            for (float v : a.values) r.add(double(v));
            merge(a.name, r);
        }
        spent.give(std::move(frame));
    }
    std::printf("%s\n", path.c_str());
    if (seq.frame_count() > 1)
        std::printf("  frames     %d-%d (%d)\n", seq.first_frame(), seq.last_frame(), seq.frame_count());
    if (min_points == max_points) std::printf("  points     %zu\n", max_points);
    else std::printf("  points     %zu..%zu per frame\n", min_points, max_points);
    if (max_faces > 0) {
        if (min_faces == max_faces) std::printf("  triangles  %zu\n", max_faces);
        else std::printf("  triangles  %zu..%zu per frame\n", min_faces, max_faces);
    }
    const std::string first_file = seq.where(seq.first_frame());
    std::string ext = std::filesystem::path(first_file).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    if (ext == ".vdb") {
        // Which grid the points came from, and what else the file holds.
        std::string grids;
        for (const core::VdbGridSummary& g : core::list_vdb_grids(first_file))
            grids += (grids.empty() ? "" : ", ") + (g.name.empty() ? std::string("(unnamed)") : g.name) + " (" +
                     (g.is_points ? std::string("points") : g.value_type) + ")";
        std::printf("  grids      %s\n", grids.c_str());
    }
    std::printf("  channels   position%s%s%s\n", first.has_velocities() ? ", velocity" : "",
                first.has_normals() ? ", normal" : "", first.has_ids() ? ", id" : "");
    if (!bounds.is_empty)
        std::printf("  bounds     (%g, %g, %g) .. (%g, %g, %g)\n", double(bounds.min.x), double(bounds.min.y),
                    double(bounds.min.z), double(bounds.max.x), double(bounds.max.y), double(bounds.max.z));
    if (!order.empty()) {
        std::printf("  attributes (min .. max over all frames)\n");
        for (const std::string& name : order) print_range(name.c_str(), channels[name]);
    }
    return 0;
}

const char* interpolation_name(core::GltfInterpolation i) {
    switch (i) {
        case core::GltfInterpolation::Linear: return "LINEAR";
        case core::GltfInterpolation::Step: return "STEP";
        case core::GltfInterpolation::CubicSpline: return "CUBICSPLINE";
    }
    return "?";
}

int info_gltf(const std::string& path) {
    const auto asset = std::make_shared<const core::GltfAsset>(core::load_gltf(path));
    const stamps::GltfBrush brush(asset, std::filesystem::path(path).filename().string());
    const core::GltfAsset& a = *asset;
    std::printf("%s (glTF 2.0)\n", path.c_str());
    std::printf("  nodes      %zu\n", a.nodes.size());
    std::printf("  meshes     %zu\n", a.meshes.size());
    for (size_t i = 0; i < a.meshes.size(); ++i) {
        const core::GltfMesh& m = a.meshes[i];
        size_t verts = 0, tris = 0;
        for (const core::GltfPrimitive& p : m.primitives) {
            verts += p.positions.size();
            tris += p.triangles.size();
        }
        std::printf("    %zu '%s': %zu primitive(s), %zu vertices, %zu triangles, %zu morph target(s)", i,
                    m.name.c_str(), m.primitives.size(), verts, tris, m.target_count());
        if (!m.target_names.empty()) {
            std::string names;
            for (const std::string& n : m.target_names) names += (names.empty() ? "" : ", ") + n;
            std::printf(" (%s)", names.c_str());
        }
        std::printf("\n");
    }
    std::printf("  skins      %zu\n", a.skins.size());
    for (size_t i = 0; i < a.skins.size(); ++i)
        std::printf("    %zu '%s': %zu joints\n", i, a.skins[i].name.c_str(), a.skins[i].joints.size());
    std::printf("  materials  %zu, images %zu\n", a.materials.size(), a.images.size());
    for (size_t i = 0; i < a.materials.size(); ++i) {
        const core::GltfMaterial& m = a.materials[i];
        std::printf("    %zu '%s': base colour (%g, %g, %g, %g), metallic %g, roughness %g%s%s\n", i, m.name.c_str(),
                    double(m.base_color.r), double(m.base_color.g), double(m.base_color.b), double(m.base_color.a),
                    double(m.metallic), double(m.roughness), m.base_color_texture.is_present() ? ", textured" : "",
                    m.is_double_sided ? ", double-sided" : "");
    }
    std::printf("  clips      %zu\n", a.animations.size());
    for (const core::GltfAnimation& anim : a.animations) {
        std::string kinds;
        for (const core::GltfSampler& s : anim.samplers) {
            const std::string k = interpolation_name(s.interpolation);
            if (kinds.find(k) == std::string::npos) kinds += (kinds.empty() ? "" : "/") + k;
        }
        std::printf("    %-12s %8.4g s  %zu channel(s), %s\n", anim.name.c_str(), double(anim.duration),
                    anim.channels.size(), kinds.c_str());
    }
    const stamps::BrushFrame& f = brush.frame();
    std::printf("  brush      radius %.6g about (%g, %g, %g); forward (%g, %g, %g), up (%g, %g, %g)\n",
                double(f.radius), double(f.center.x), double(f.center.y), double(f.center.z), double(f.forward.x),
                double(f.forward.y), double(f.forward.z), double(f.up.x), double(f.up.y), double(f.up.z));
    return 0;
}

int info_image(const std::string& path) {
    const render::Image image = render::read_image(path);
    std::printf("%s\n", path.c_str());
    std::printf("  resolution %dx%d\n", image.width, image.height);
    std::printf("  channels   %d (min .. max)\n", image.channel_count());
    for (int c = 0; c < image.channel_count(); ++c) {
        Range r;
        size_t non_finite = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const float v = image.at(x, y, c);
                if (std::isfinite(v)) r.add(double(v));
                else ++non_finite;
            }
        print_range(image.channels[size_t(c)].c_str(), r);
        if (non_finite) std::printf("    %-16s %zu non-finite values\n", "", non_finite);
    }
    if (!image.metadata.empty()) {
        std::printf("  metadata\n");
        for (const auto& [key, value] : image.metadata) std::printf("    %-24s %s\n", key.c_str(), value.c_str());
    }
    return 0;
}

bool has_image_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return ext == ".exr" || ext == ".png" || ext == ".hdr" || ext == ".jpg" || ext == ".tif" || ext == ".tiff";
}

}  // namespace

namespace {

int info_tracks(const std::string& path) {
    const core::Tracks t = core::read_tracks(path);
    const core::ClusterSummary s = core::summarize(t);
    size_t samples = 0;
    float rmin = 0, rmax = 0;
    for (const core::ClusterTrack& c : t.clusters)
        for (const core::ClusterSample& x : c.samples) {
            rmin = samples ? std::min(rmin, x.radius) : x.radius;
            rmax = samples ? std::max(rmax, x.radius) : x.radius;
            ++samples;
        }
    std::printf("%s (mstamp.tracks/1)\n", path.c_str());
    std::printf("  frames     %d-%d at %g fps\n", t.first_frame, t.last_frame, t.fps);
    std::printf("  params     radius %g, tolerance %g, max velocity %g, velocity %s, min points %d\n",
                t.params.radius, t.params.tolerance, t.params.max_velocity,
                t.params.velocity == core::VelocityMode::Points ? "points" : "cluster", t.params.min_points);
    std::printf("  clusters   %zu (%zu samples): %zu births, %zu deaths, %zu splits, %zu merges\n", s.clusters,
                samples, s.births, s.deaths, s.splits, s.merges);
    if (samples)
        std::printf("  radius     %g .. %g, mean %g\n", double(rmin), double(rmax), s.mean_radius);
    std::string features;
    for (const std::string& f : t.feature_names) features += (features.empty() ? "" : ", ") + f;
    if (!features.empty()) std::printf("  features   %s\n", features.c_str());
    return 0;
}

int info_stamps(const std::string& path) {
    const stamps::StampSet set = stamps::read_stamps(path);
    std::map<std::string, size_t> per_brush, per_layer, per_clip;
    for (const stamps::StampInstance& st : set.stamps) {
        ++per_brush[set.name(st.brush)];
        ++per_layer[set.name(st.layer)];
        ++per_clip[set.name(st.brush) + (st.clip ? "/" + set.name(st.clip) : std::string("/(rest)"))];
    }
    std::printf("%s (mstamp.stamps/1)\n", path.c_str());
    if (!set.frames.empty())
        std::printf("  frames     %d-%d (%zu) at %g fps\n", set.frames.front().frame, set.frames.back().frame,
                    set.frames.size(), set.fps);
    std::printf("  stamps     %zu instances\n", set.instance_count());
    auto list = [](const char* label, const std::map<std::string, size_t>& m) {
        std::printf("  %-10s", label);
        bool first = true;
        for (const auto& [k, n] : m) {
            std::printf("%s%s %zu", first ? " " : ", ", k.c_str(), n);
            first = false;
        }
        std::printf("\n");
    };
    list("layers", per_layer);
    list("brushes", per_brush);
    list("clips", per_clip);
    return 0;
}

}  // namespace

int run_info(Args& args) {
    const std::string path = args.positional(0, "FILE");
    args.finish(1);
    if (core::is_gltf_path(path)) return info_gltf(path);
    if (has_image_extension(path)) return info_image(path);
    if (std::filesystem::path(path).extension() == ".json") {
        const std::string text = core::read_file(path);
        if (text.find("\"mstamp.tracks/1\"") != std::string::npos) return info_tracks(path);
        if (text.find("\"mstamp.stamps/1\"") != std::string::npos) return info_stamps(path);
        throw Error(path, "not a tracks or stamps file (no \"format\": \"mstamp.tracks/1\" or \"mstamp.stamps/1\")");
    }
    return info_sequence(path);
}

}  // namespace mstamp::tools
