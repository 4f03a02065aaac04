// Pose keys (time and parameter quantisation), brush frames, and opening brushes by name.
#include "stamps/brush.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/frame.h"
#include "core/io/gltf_source.h"
#include "stamps/gltf_brush.h"
#include "stamps/leaf_brush.h"
#include "stamps/spring_brush.h"

namespace mstamp::stamps {

namespace {
std::atomic<uint64_t> g_next_brush_id{1};
constexpr double kPi = 3.14159265358979323846;

/// The deformers every brush takes, in Deformation's order, with their quantisation steps:
/// nearly equal values share one pose (and one BLAS).
const ParamInfo kDeformers[5] = {
    {"stretch", 1.0, 0.1, 10.0, 1.0 / 16.0},
    {"taper", 0.0, -1.0, 4.0, 1.0 / 64.0},
    {"twist", 0.0, -4 * kPi, 4 * kPi, 1.0 / 32.0},
    {"bend", 0.0, -2 * kPi, 2 * kPi, 1.0 / 8.0},
    {"bend_axis", 0.0, -kPi, kPi, kPi / 32.0},
};
}  // namespace

Brush::Brush(std::string name, std::vector<ParamInfo> params)
    : m_name(std::move(name)), m_id(g_next_brush_id.fetch_add(1)), m_params(std::move(params)) {
    for (size_t d = 0; d < std::size(kDeformers); ++d) {
        auto own = std::find_if(m_params.begin(), m_params.end(),
                                [&](const ParamInfo& p) { return p.name == kDeformers[d].name; });
        if (own == m_params.end()) {
            m_applied[d] = int(m_params.size());
            m_params.push_back(kDeformers[d]);
        }
    }
    for (size_t i = 0; i < m_params.size(); ++i) {
        if (m_params[i].name == "bend") m_bend = int(i);
        if (m_params[i].name == "bend_axis") m_bend_axis = int(i);
    }
    MSTAMP_CHECK(m_params.size() <= kMaxBrushParams);
    for (const ParamInfo& p : m_params) MSTAMP_CHECK(p.step > 0.0 && p.min <= p.max);
}

core::Mesh Brush::pose(const PoseKey& key) const {
    core::Mesh mesh = pose_shape(key);
    const Deformation d = deformation(key);
    if (!d.is_identity()) deform(mesh, deform_frame(), d);
    return mesh;
}

Deformation Brush::deformation(const PoseKey& key) const {
    Deformation d;
    double* fields[5] = {&d.stretch, &d.taper, &d.twist, &d.bend, &d.bend_axis};
    for (size_t i = 0; i < 5; ++i)
        if (m_applied[i] >= 0) *fields[i] = key_param(key, size_t(m_applied[i]));
    return d;
}

DeformFrame Brush::deform_frame() const {
    DeformFrame f;
    f.forward = m_frame.forward;
    f.up = m_frame.up;
    f.pivot = m_frame.pivot;
    f.s0 = m_frame.forward_min;
    f.s1 = m_frame.forward_max;
    return f;
}

int Brush::clip_index(const std::string& clip) const {
    const std::vector<ClipInfo> list = clips();
    std::string names;
    for (size_t i = 0; i < list.size(); ++i) {
        if (list[i].name == clip) return int(i);
        names += (i ? ", " : "") + list[i].name;
    }
    throw Error(m_name,
                "animation '" + clip + "' not found; clips: " + (names.empty() ? "(none)" : names));
}

void Brush::set_pose_rate(double poses_per_second) {
    if (!(poses_per_second > 0.0) || !std::isfinite(poses_per_second))
        throw Error(m_name, "pose rate must be > 0, got " + std::to_string(poses_per_second));
    m_pose_rate = poses_per_second;
}

double Brush::clip_duration(int) const { return 0.0; }

PoseKey Brush::key(int clip, double time_seconds, const core::Playback& playback,
                   const std::vector<double>& values) const {
    PoseRequest r;
    r.clip = clip;
    r.time_seconds = time_seconds;
    r.playback = playback;
    r.params = values;
    return key(r);
}

int Brush::morph_index(const std::string& target) const {
    const std::vector<std::string> names = morph_targets();
    for (size_t i = 0; i < names.size(); ++i)
        if (!names[i].empty() && names[i] == target) return int(i);
    if (target.size() > 1 && target[0] == '#' && target.size() < 10 &&
        target.find_first_not_of("0123456789", 1) == std::string::npos) {
        const unsigned long i = std::stoul(target.substr(1));
        if (i < names.size()) return int(i);
    }
    std::string list;
    for (size_t i = 0; i < names.size(); ++i) list += (i ? ", " : "") + (names[i].empty() ? "#" + std::to_string(i) : names[i]);
    throw Error(m_name, "no morph target '" + target + "'; targets: " + (list.empty() ? "(none)" : list));
}

double Brush::key_blend_weight(const PoseKey& key) const { return double(key.blend_weight) / kBlendSteps; }
double Brush::key_morph_weight(const PoseKey& key, size_t i) const {
    MSTAMP_CHECK(i < key.morph_weight.size());
    return double(key.morph_weight[i]) / kMorphSteps;
}

PoseKey Brush::key(const PoseRequest& r) const {
    const std::vector<double>& values = r.params;
    const int clip = r.clip;
    PoseKey k;
    k.clip = clip;
    auto time_step = [&](int c, double t) {
        return c < 0 ? int64_t(0) : int64_t(std::llround(core::clip_time(t, clip_duration(c), r.playback) * m_pose_rate));
    };
    k.time_step = time_step(clip, r.time_seconds);
    if (r.blend_clip >= 0 && clip >= 0) {
        // Weight of `clip` in steps of 1/32: all of it is no blend; none of it is the other pose.
        const long w = std::lround(std::clamp(std::isfinite(r.blend_weight) ? r.blend_weight : 1.0, 0.0, 1.0) * kBlendSteps);
        if (w == 0) {
            k.clip = r.blend_clip;
            k.time_step = time_step(r.blend_clip, r.blend_time_seconds);
        } else if (w < long(kBlendSteps)) {
            k.blend_clip = r.blend_clip;
            k.blend_time_step = time_step(r.blend_clip, r.blend_time_seconds);
            k.blend_weight = int32_t(w);
        }
    }
    MSTAMP_CHECK(r.morphs.size() <= kMaxMorphOverrides);
    std::vector<std::pair<int, double>> morphs = r.morphs;
    std::sort(morphs.begin(), morphs.end());
    for (size_t i = 0; i < morphs.size(); ++i) {
        MSTAMP_CHECK(morphs[i].first >= 0 && (i == 0 || morphs[i].first != morphs[i - 1].first));
        k.morph_target[i] = morphs[i].first;
        const double w = std::isfinite(morphs[i].second) ? std::clamp(morphs[i].second, -4.0, 4.0) : 0.0;
        k.morph_weight[i] = int32_t(std::lround(w * kMorphSteps));
    }
    MSTAMP_CHECK(values.size() <= m_params.size());
    for (size_t i = 0; i < m_params.size(); ++i) {
        const ParamInfo& p = m_params[i];
        double v = i < values.size() ? values[i] : p.default_value;
        if (!std::isfinite(v)) v = p.default_value;
        if (int(i) == m_bend_axis) {
            // An angle: wrapped a full turn into [-π, π), the half turn itself kept at -π.
            const long turn = std::lround(2 * kPi / p.step);
            long q = std::lround(v / p.step) % turn;
            if (q < 0) q += turn;
            if (q >= (turn + 1) / 2) q -= turn;
            k.params[i] = int32_t(q);
            continue;
        }
        v = std::clamp(v, p.min, p.max);
        k.params[i] = int32_t(std::lround(v / p.step));
    }
    // Without a bend its plane does not matter: one key for every axis.
    if (m_bend >= 0 && m_bend_axis >= 0 && k.params[size_t(m_bend)] == 0) k.params[size_t(m_bend_axis)] = 0;
    return k;
}

double Brush::key_param(const PoseKey& key, size_t i) const {
    MSTAMP_CHECK(i < m_params.size());
    return double(key.params[i]) * m_params[i].step;
}

std::vector<double> Brush::param_values(const std::map<std::string, double>& named) const {
    std::vector<double> values;
    for (const ParamInfo& p : m_params) values.push_back(p.default_value);
    for (const auto& entry : named) {
        const std::string& name = entry.first;  // (clang 14 cannot capture a structured binding)
        const double value = entry.second;
        auto it = std::find_if(m_params.begin(), m_params.end(),
                               [&](const ParamInfo& p) { return p.name == name; });
        if (it == m_params.end()) {
            std::string list;
            for (const ParamInfo& p : m_params) list += (list.empty() ? "" : ", ") + p.name;
            throw Error(m_name, "unknown parameter '" + name +
                                    "'; parameters: " + (list.empty() ? "(none)" : list));
        }
        values[size_t(it - m_params.begin())] = value;
    }
    return values;
}

void Brush::fit_frame(const core::Mesh& rest) {
    const core::Bounds b = core::bounds_of(rest.positions);
    m_frame.forward_min = m_frame.forward_max = 0.0;
    for (size_t i = 0; i < rest.positions.size(); ++i) {
        const double s = double(glm::dot(rest.positions[i], m_frame.forward));
        m_frame.forward_min = i ? std::min(m_frame.forward_min, s) : s;
        m_frame.forward_max = i ? std::max(m_frame.forward_max, s) : s;
    }
    m_frame.center = b.is_empty ? glm::vec3(0.0f) : 0.5f * (b.min + b.max);
    float r2 = 0.0f;
    for (const glm::vec3& p : rest.positions) {
        const glm::vec3 d = p - m_frame.center;
        r2 = std::max(r2, glm::dot(d, d));
    }
    m_frame.radius = std::sqrt(r2);
}

std::unique_ptr<Brush> open_brush(const std::string& spec) {
    if (spec == "spring") return std::make_unique<SpringBrush>();
    if (spec == "petal") return std::make_unique<LeafBrush>(LeafBrush::Shape::Petal);
    if (spec == "leaf") return std::make_unique<LeafBrush>(LeafBrush::Shape::Leaf);
    if (core::is_gltf_path(spec)) return std::make_unique<GltfBrush>(spec);
    throw Error(spec, "not a brush: expected a .gltf/.glb file or one of spring, petal, leaf");
}

}  // namespace mstamp::stamps
