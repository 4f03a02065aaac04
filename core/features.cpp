// Feature columns: positions, velocities, normals, time, age, curvature and attributes.
#include "core/features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/mesh_geometry.h"

namespace mstamp::core {

namespace {

void component(const std::vector<glm::vec3>& v, int k, std::vector<float>& out) {
    out.resize(v.size());
    for (size_t i = 0; i < v.size(); ++i) out[i] = v[i][k];
}

int axis_of(std::string_view name) { return name.back() - 'x'; }

std::string known_list(const Frame& frame) {
    std::string list;
    for (const std::string& s : standard_feature_names()) list += (list.empty() ? "" : ", ") + s;
    for (const Attribute& a : frame.attributes) list += ", " + a.name;
    return list;
}

}  // namespace

const std::vector<std::string>& standard_feature_names() {
    static const std::vector<std::string> kNames = {"P.x",   "P.y",   "P.z", "V.x",      "V.y",
                                                    "V.z",   "speed", "N.x", "N.y",      "N.z",
                                                    "frame", "time",  "age", "curvature", "id"};
    return kNames;
}

bool is_standard_feature(std::string_view name) {
    const auto& names = standard_feature_names();
    return std::find(names.begin(), names.end(), name) != names.end();
}

FeatureExtractor::FeatureExtractor(double fps, std::vector<std::string> names)
    : m_fps(fps), m_names(std::move(names)) {
    if (!(fps > 0.0)) throw Error("", "fps must be > 0, got " + std::to_string(fps));
}

const std::vector<glm::vec3>& FeatureExtractor::normals(const Frame& frame) {
    if (frame.has_normals()) return frame.normals;
    if (!m_normals_ready) {
        m_normals = frame.is_mesh() ? vertex_normals(frame.positions, frame.triangles)
                                    : std::vector<glm::vec3>(frame.size(), glm::vec3(0.0f));
        m_normals_ready = true;
    }
    return m_normals;
}

void FeatureExtractor::ages(const Frame& frame, std::vector<float>& out) {
    if (!frame.has_ids()) {
        out.assign(frame.size(), float(frame.frame - m_first_frame));
        return;
    }
    out.resize(frame.size());
    for (size_t i = 0; i < frame.size(); ++i) out[i] = float(frame.frame - birth_of(frame.ids[i], frame.frame));
}

namespace {
constexpr int kUnseen = std::numeric_limits<int>::min();
}  // namespace

int FeatureExtractor::birth_of(int64_t id, int frame) {
    const bool in_dense = id >= 0 && uint64_t(id) < m_dense_birth.size();
    if (in_dense && m_dense_birth[size_t(id)] != kUnseen) return m_dense_birth[size_t(id)];
    if (!m_id_birth.empty())
        if (auto it = m_id_birth.find(id); it != m_id_birth.end()) return it->second;
    // A new id. The vector grows to cover it while it stays within a few times the ids seen,
    // so memory follows the ids, not the largest one.
    ++m_ids_seen;
    const uint64_t bound = 4 * uint64_t(m_ids_seen) + 4096;
    if (id >= 0 && uint64_t(id) < bound) {
        if (!in_dense)
            m_dense_birth.resize(size_t(std::min<uint64_t>(bound, std::max<uint64_t>(uint64_t(id) + 1, 2 * m_dense_birth.size()))),
                                 kUnseen);
        m_dense_birth[size_t(id)] = frame;
    } else {
        m_id_birth.emplace(id, frame);
    }
    return frame;
}

void FeatureExtractor::add_column(FeatureTable& table, const Frame& frame, const std::string& name,
                                  const std::string& where) {
    const size_t n = frame.size();
    auto require_velocities = [&] {
        if (n > 0 && !frame.has_velocities())
            throw Error(where, "feature '" + name + "' needs velocities and the frame has none");
    };
    // The column's memory: a spent table's when one was given (every value is overwritten).
    std::vector<float> values;
    if (!m_spare.empty()) {
        values = std::move(m_spare.back());
        m_spare.pop_back();
    }
    // Attributes shadow standard names (an `age` attribute is the age).
    if (const Attribute* a = frame.attribute(name)) {
        values.assign(a->values.begin(), a->values.end());
        table.columns.push_back({name, std::move(values)});
        return;
    }
    if (name == "P.x" || name == "P.y" || name == "P.z") {
        component(frame.positions, axis_of(name), values);
    } else if (name == "V.x" || name == "V.y" || name == "V.z") {
        require_velocities();
        component(frame.velocities, axis_of(name), values);
    } else if (name == "speed") {
        require_velocities();
        values.resize(n);
        for (size_t i = 0; i < n; ++i) values[i] = glm::length(frame.velocities[i]);
    } else if (name == "N.x" || name == "N.y" || name == "N.z") {
        component(normals(frame), axis_of(name), values);
    } else if (name == "frame") {
        values.assign(n, float(frame.frame));
    } else if (name == "time") {
        values.assign(n, float(double(frame.frame) / m_fps));
    } else if (name == "age") {
        ages(frame, values);
    } else if (name == "curvature") {
        if (!frame.is_mesh())
            throw Error(where, "feature 'curvature' needs a mesh and the frame has no faces");
        values = mean_curvature(frame.positions, frame.triangles, normals(frame));
    } else if (name == "id") {
        if (!frame.has_ids()) throw Error(where, "feature 'id' needs ids and the frame has none");
        values.resize(n);
        for (size_t i = 0; i < n; ++i) values[i] = float(frame.ids[i]);
    } else {
        throw Error(where, "unknown feature '" + name + "' (known: " + known_list(frame) + ")");
    }
    table.columns.push_back({name, std::move(values)});
}

FeatureTable FeatureExtractor::extract(const Frame& frame, const std::string& where, FeatureTable reuse) {
    if (m_has_fed && frame.frame < m_last_frame)
        throw Error(where, "frame " + std::to_string(frame.frame) + " fed after frame " +
                               std::to_string(m_last_frame) + ": features need frames in order");
    if (!m_has_fed) m_first_frame = frame.frame;
    m_has_fed = true;
    m_last_frame = frame.frame;
    m_normals_ready = false;
    m_normals.clear();
    m_spare.clear();
    for (Attribute& c : reuse.columns) m_spare.push_back(std::move(c.values));

    FeatureTable table;
    table.frame = frame.frame;
    table.time_seconds = double(frame.frame) / m_fps;
    table.point_count = frame.size();
    if (!m_names.empty()) {
        for (const std::string& name : m_names) {
            const bool is_duplicate =
                std::any_of(table.columns.begin(), table.columns.end(),
                            [&](const Attribute& c) { return c.name == name; });
            if (!is_duplicate) add_column(table, frame, name, where);
        }
    } else {
        for (const std::string& name : standard_feature_names()) {
            if (frame.attribute(name)) continue;  // listed with the attributes below
            if (name == "curvature" && !frame.is_mesh()) continue;
            if (name == "id" && !frame.has_ids()) continue;
            if ((name[0] == 'V' || name == "speed") && !frame.has_velocities()) continue;
            add_column(table, frame, name, where);
        }
        for (const Attribute& a : frame.attributes) table.columns.push_back(a);
    }
    m_normals.clear();
    m_normals.shrink_to_fit();
    m_spare.clear();
    return table;
}

}  // namespace mstamp::core
