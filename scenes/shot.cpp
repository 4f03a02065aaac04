// Shot rendering: stamps → placements → per-frame scene (ShotAssembler) → path tracer → EXR.
#include "scenes/shot.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <unordered_map>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/io/frame_pattern.h"
#include "core/io/frame_reader.h"
#include "core/mesh_geometry.h"
#include "render/base_geometry.h"
#include "render/cryptomatte.h"
#include "render/film.h"
#include "render/renderer.h"
#include "render/shot_frame.h"

namespace mstamp::scenes {

namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Position, orientation and scale of a stamp at some time.
struct StampPose {
    glm::vec3 position{0.0f};
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};
};

StampPose pose_of(const stamps::StampInstance& s) { return {s.position, glm::normalize(s.orientation), s.scale}; }

StampPose mix(const StampPose& a, const StampPose& b, float t) {
    glm::quat q = b.orientation;
    if (glm::dot(a.orientation, q) < 0) q = -q;
    return {glm::mix(a.position, b.position, t), glm::normalize(glm::slerp(a.orientation, q, t)),
            glm::mix(a.scale, b.scale, t)};
}

glm::mat4 matrix_of(const StampPose& p, const glm::vec3& pivot) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), p.position) * glm::mat4_cast(p.orientation);
    m = glm::scale(m, p.scale);
    return glm::translate(m, -pivot);
}

/// The frame record of `frame` in `set`, or nullptr.
const stamps::StampFrame* find_frame(const stamps::StampSet& set, int frame) {
    auto it = std::lower_bound(set.frames.begin(), set.frames.end(), frame,
                               [](const stamps::StampFrame& f, int n) { return f.frame < n; });
    return it != set.frames.end() && it->frame == frame ? &*it : nullptr;
}

/// Stamps of `frame` by id.
std::unordered_map<int, const stamps::StampInstance*> stamps_by_id(const stamps::StampSet& set, int frame) {
    std::unordered_map<int, const stamps::StampInstance*> out;
    if (const stamps::StampFrame* f = find_frame(set, frame))
        for (const stamps::StampInstance& s : set.stamps_of(*f)) out.emplace(s.id, &s);
    return out;
}

/// The pose of stamp `s` (on frame f) at f + `offset` frames, from its neighbour on f ± 1;
/// nullopt when the neighbour does not exist.
std::optional<StampPose> pose_at(const stamps::StampInstance& s, double offset,
                                 const std::unordered_map<int, const stamps::StampInstance*>& previous,
                                 const std::unordered_map<int, const stamps::StampInstance*>& next) {
    if (offset == 0) return pose_of(s);
    const auto& side = offset > 0 ? next : previous;
    auto it = side.find(s.id);
    if (it == side.end()) return std::nullopt;
    return offset > 0 ? mix(pose_of(s), pose_of(*it->second), float(offset))
                      : mix(pose_of(*it->second), pose_of(s), float(1 + offset));
}

/// `image` without the channels `keep` rejects.
void drop_channels(render::Image& image, const std::function<bool(const std::string&)>& keep) {
    std::vector<int> kept;
    for (int c = 0; c < image.channel_count(); ++c)
        if (keep(image.channels[size_t(c)])) kept.push_back(c);
    if (int(kept.size()) == image.channel_count()) return;
    const size_t n = size_t(image.width) * size_t(image.height), from = image.channels.size(), to = kept.size();
    std::vector<float> pixels(n * to);
    for (size_t i = 0; i < n; ++i)
        for (size_t k = 0; k < to; ++k) pixels[i * to + k] = image.pixels[i * from + size_t(kept[k])];
    std::vector<std::string> channels;
    for (int c : kept) channels.push_back(image.channels[size_t(c)]);
    image.pixels = std::move(pixels);
    image.channels = std::move(channels);
}

bool aov_wanted(const AovSet& a, const std::string& channel) {
    if (channel == "R" || channel == "G" || channel == "B" || channel == "A") return true;
    if (channel.rfind("albedo.", 0) == 0) return a.albedo;
    if (channel.rfind("N.", 0) == 0) return a.normal;
    if (channel == "Z") return a.depth;
    if (channel == "stamp_id") return a.stamp_id;
    if (channel == "cluster_id") return a.cluster_id;
    if (channel == "brush") return a.brush;
    if (channel == "spp") return a.spp;
    return true;
}

}  // namespace

std::string frame_output_path(const RenderDesc& render, const std::string& out_dir, int frame) {
    const std::string path = core::FramePattern(render.output).path(frame);
    if (out_dir.empty()) return path;
    return (fs::path(out_dir) / fs::path(path).filename()).string();
}

bool is_complete_frame(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return false;
    try {
        render::read_image(path);
        return true;
    } catch (const Error&) {
        return false;
    }
}

int ShotBrushes::find(const std::string& layer, const std::string& brush) const {
    for (size_t i = 0; i < brushes.size(); ++i)
        if (layers[i] == layer && names[i] == brush) return int(i);
    return -1;
}

ShotBrushes collect_brushes(const SceneDesc& scene, const std::vector<std::unique_ptr<LayerBrushes>>& loaded) {
    MSTAMP_CHECK(loaded.size() == scene.layers.size());
    ShotBrushes out;
    for (size_t l = 0; l < scene.layers.size(); ++l)
        for (size_t b = 0; b < scene.layers[l].brushes.size(); ++b) {
            out.brushes.push_back(loaded[l]->brushes.at(b).get());
            out.layers.push_back(scene.layers[l].name);
            out.names.push_back(scene.layers[l].brushes[b].name);
        }
    return out;
}

std::vector<render::StampPlacement> place_stamps(const stamps::StampSet& set, int frame, const ShotBrushes& brushes,
                                                 const MotionBlurDesc& blur, const std::string& where) {
    std::vector<render::StampPlacement> out;
    const stamps::StampFrame* f = find_frame(set, frame);
    if (!f) return out;
    std::unordered_map<int, const stamps::StampInstance*> previous, next;
    if (blur.enabled) {
        if (blur.open < 0 || blur.close < 0) previous = stamps_by_id(set, frame - 1);
        if (blur.open > 0 || blur.close > 0) next = stamps_by_id(set, frame + 1);
    }
    // Brush and clip look-ups repeat for every stamp: resolve each (brush, clip) name once.
    std::map<std::pair<stamps::NameId, stamps::NameId>, int> brush_of;
    std::map<std::pair<int, stamps::NameId>, int> clip_of;
    std::map<std::string, double> named;
    out.reserve(f->count);
    for (const stamps::StampInstance& s : set.stamps_of(*f)) {
        const std::string at = where + ": frame " + std::to_string(frame) + ": stamp " + std::to_string(s.id) +
                               " (layer " + set.name(s.layer) + ", cluster " + std::to_string(s.cluster) + ")";
        auto [bit, new_brush] = brush_of.emplace(std::pair{s.layer, s.brush}, -1);
        if (new_brush) bit->second = brushes.find(set.name(s.layer), set.name(s.brush));
        if (bit->second < 0) {
            std::string known;
            for (size_t i = 0; i < brushes.names.size(); ++i)
                if (brushes.layers[i] == set.name(s.layer)) known += (known.empty() ? "" : ", ") + brushes.names[i];
            throw Error(at, "brush '" + set.name(s.brush) + "' is not a brush of layer '" + set.name(s.layer) +
                                "' (its brushes: " + (known.empty() ? "none" : known) + ")");
        }
        const stamps::Brush& brush = *brushes.brushes[size_t(bit->second)];
        render::StampPlacement p;
        p.brush = bit->second;
        auto clip_index = [&](stamps::NameId clip) {
            auto [cit, new_clip] = clip_of.emplace(std::pair{p.brush, clip}, -1);
            if (new_clip) {
                try {
                    cit->second = brush.clip_index(set.name(clip));
                } catch (const Error& e) {
                    rethrow_with_context(e, at);
                }
            }
            return cit->second;
        };
        if (s.clip != 0) p.clip = clip_index(s.clip);
        p.clip_time_seconds = s.clip_time;
        if (s.blend_clip != 0) {
            p.blend_clip = clip_index(s.blend_clip);
            p.blend_clip_time_seconds = s.blend_clip_time;
            p.blend_weight = s.blend_weight;
        }
        if (s.morph_count > stamps::kMaxMorphOverrides)
            throw Error(at, std::to_string(s.morph_count) + " morph weights; a stamp takes at most " +
                                std::to_string(stamps::kMaxMorphOverrides));
        for (const stamps::StampParam& m : set.morphs_of(s)) {
            try {
                p.morphs.emplace_back(brush.morph_index(set.name(m.name)), m.value);
            } catch (const Error& e) {
                rethrow_with_context(e, at);
            }
        }
        if (s.params_count > 0) {
            named.clear();
            for (const stamps::StampParam& param : set.params_of(s)) named[set.name(param.name)] = param.value;
            try {
                p.params = brush.param_values(named);
            } catch (const Error& e) {
                rethrow_with_context(e, at);
            }
        }
        const glm::vec3 pivot = brush.frame().pivot;
        p.transform = matrix_of(pose_of(s), pivot);
        if (blur.enabled) {
            auto open = pose_at(s, blur.open, previous, next);
            auto close = pose_at(s, blur.close, previous, next);
            if (open && close) {
                p.transform = matrix_of(*open, pivot);
                p.transform_close = matrix_of(*close, pivot);
                p.has_motion_blur = true;
            }
        }
        p.opacity = std::clamp(s.opacity, 0.0f, 1.0f);
        p.tint = s.tint;
        p.stamp_id = s.id;
        p.cluster_id = s.cluster;
        out.push_back(std::move(p));
    }
    return out;
}

ShotRenderer::ShotRenderer(const SceneDesc& scene, const std::vector<std::unique_ptr<LayerBrushes>>& brushes,
                           const stamps::StampSet& stamps, ShotOptions options)
    : m_scene(scene), m_stamps(stamps), m_options(std::move(options)) {
    if (!scene.render) throw Error(scene.path, "the scene has no 'render' section");
    m_render = *scene.render;
    if (m_options.samples) m_render.samples = *m_options.samples;
    if (m_options.noise_target) m_render.noise_target = *m_options.noise_target;
    if (m_options.resolution) std::tie(m_render.width, m_render.height) = *m_options.resolution;
    m_brushes = collect_brushes(scene, brushes);
    m_texture_decoder = render::make_texture_decoder(m_render.display);
    m_assembler = std::make_unique<render::ShotAssembler>(m_brushes.brushes, m_render.set, m_render.stamp_material,
                                                          size_t(512) << 20, m_texture_decoder);
}

ShotRenderer::~ShotRenderer() = default;

render::Image ShotRenderer::render_frame(int frame, core::Sequence& input, FrameReport* report) {
    FrameReport r;
    r.frame = frame;
    const RenderDesc& rd = m_render;
    render::SceneDesc desc;
    const render::CameraAnimation camera(rd.camera, rd.where + "/camera");
    desc.camera = camera.at(double(frame));
    desc.suns = rd.suns;
    desc.environment = rd.environment;
    desc.settings.width = rd.width;
    desc.settings.height = rd.height;
    desc.settings.samples = rd.samples;
    desc.settings.noise_target = rd.noise_target;
    desc.settings.min_samples = rd.min_samples;
    desc.settings.transparent_shadows = rd.transparent_shadows;
    desc.settings.seed = rd.seed;
    desc.settings.max_depth = rd.max_depth;
    desc.settings.clamp = rd.clamp;
    desc.settings.frame = frame;
    desc.settings.show_progress = m_options.show_progress;
    const bool cryptomatte = rd.aovs.crypto_stamp || rd.aovs.crypto_brush;
    desc.settings.cryptomatte = cryptomatte;
    desc.materials.push_back(rd.base_material);
    desc.texture_decoder = m_texture_decoder;

    // Base animation.
    const auto surfacing_start = std::chrono::steady_clock::now();
    if (rd.base.mode != render::BaseMode::Hidden) {
        const core::Frame base = input.frame(frame);
        const std::string where = m_scene.input.path + " frame " + std::to_string(frame);
        render::add_base_geometry(base, rd.base, where, desc);
        if (rd.motion_blur.enabled && rd.base.mode == render::BaseMode::Mesh && base.has_velocities() &&
            !desc.meshes.empty()) {
            // Vertices at shutter open and close along their velocities (constant topology).
            render::MeshDesc& mesh = desc.meshes.back();
            const float dt = float(1.0 / m_scene.frames.fps);
            mesh.positions_close = mesh.positions;
            for (size_t i = 0; i < mesh.positions.size(); ++i) {
                mesh.positions[i] = base.positions[i] + base.velocities[i] * float(rd.motion_blur.open) * dt;
                mesh.positions_close[i] = base.positions[i] + base.velocities[i] * float(rd.motion_blur.close) * dt;
            }
        }
        for (const render::MeshDesc& m : desc.meshes) r.base_triangles += m.triangles.size();
    }
    r.surfacing_seconds = seconds_since(surfacing_start);

    // Set geometry of this frame (the simulation's moving colliders).
    for (const AnimatedSetDesc& a : rd.animated_set) {
        const std::string file = core::FramePattern(a.pattern).path(frame);
        const std::string where = a.where + ": frame " + std::to_string(frame);
        std::error_code ec;
        if (!fs::exists(file, ec))
            throw Error(where, "no such file: " + file +
                                   " (a simulation cache made before it had moving colliders? "
                                   "delete the cache folder to simulate again)");
        core::Frame f = core::read_frame_file(file);
        f.validate(file);
        render::MeshDesc m;
        m.name = a.where;
        m.positions = std::move(f.positions);
        m.triangles = std::move(f.triangles);
        m.normals = f.has_normals() ? std::move(f.normals) : core::vertex_normals(m.positions, m.triangles);
        m.material = int(desc.materials.size());
        desc.materials.push_back(a.material);
        if (!m.triangles.empty()) desc.meshes.push_back(std::move(m));
    }

    // Stamps.
    const auto assembly_start = std::chrono::steady_clock::now();
    const std::vector<render::StampPlacement> placements =
        place_stamps(m_stamps, frame, m_brushes, rd.motion_blur, m_scene.path);
    render::ShotFrameStats shot;
    std::unique_ptr<render::Scene> scene =
        m_assembler->assemble(std::move(desc), placements, m_scene.path + ": frame " + std::to_string(frame), &shot);
    r.assembly_seconds = seconds_since(assembly_start);
    r.stamps = shot.stamps;
    r.hidden = shot.hidden;
    r.prototypes = shot.prototypes;

    render::RenderStats stats;
    render::Film film = render::render(*scene, &stats);
    r.render_seconds = stats.seconds;

    render::Image image = render::film_to_image(film, stats, rd.samples, rd.seed, frame, rd.noise_target, rd.aovs.spp);
    // Frames are byte-identical from run to run (and between a farm and a workstation): the
    // render time goes to the summary, not into the file.
    std::erase_if(image.metadata, [](const auto& kv) { return kv.first == "mstamp:seconds"; });
    image.metadata.emplace_back("mstamp:scene", fs::path(m_scene.path).filename().string());
    drop_channels(image, [&](const std::string& c) { return aov_wanted(rd.aovs, c); });

    if (cryptomatte) {
        // Stamp names carry their layer ("fish/12"); brush names are the layers' brush names.
        std::unordered_map<int, std::string> stamp_names;
        if (const stamps::StampFrame* f = find_frame(m_stamps, frame))
            for (const stamps::StampInstance& s : m_stamps.stamps_of(*f))
                stamp_names.emplace(s.id, m_stamps.name(s.layer) + "/" + std::to_string(s.id));
        if (rd.aovs.crypto_stamp)
            render::add_cryptomatte(image, "CryptoStamp", film.stamp_coverage, [&](int id) {
                auto it = stamp_names.find(id);
                return it != stamp_names.end() ? it->second : "stamp " + std::to_string(id);
            });
        if (rd.aovs.crypto_brush)
            render::add_cryptomatte(image, "CryptoBrush", film.brush_coverage, [&](int id) {
                return id >= 0 && size_t(id) < m_brushes.names.size() ? m_brushes.names[size_t(id)]
                                                                      : "brush " + std::to_string(id);
            });
    }
    if (report) *report = r;
    return image;
}

FrameReport ShotRenderer::write_frame(int frame, core::Sequence& input) {
    FrameReport report;
    const render::Image image = render_frame(frame, input, &report);
    report.path = frame_output_path(m_render, m_options.out_dir, frame);
    const fs::path parent = fs::path(report.path).parent_path();
    if (!parent.empty()) core::make_directories(parent.string());
    render::write_exr(report.path, image);
    return report;
}

}  // namespace mstamp::scenes
