// Per-point features of one frame: named float columns that selection rules and clustering read.
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/frame.h"

namespace mstamp::core {

/// Feature columns of one frame, one value per point. Standard names: `P.x P.y P.z`,
/// `V.x V.y V.z`, `speed`, `N.x N.y N.z`, `frame`, `time`, `age`, `curvature` (meshes), `id`
/// (particles with ids), and every attribute of the frame under its own name.
struct FeatureTable {
    int frame = 0;
    double time_seconds = 0.0;
    size_t point_count = 0;
    std::vector<Attribute> columns;

    const Attribute* find(std::string_view name) const {
        for (const Attribute& c : columns)
            if (c.name == name) return &c;
        return nullptr;
    }
};

/// The standard feature names, in the order tables list them.
const std::vector<std::string>& standard_feature_names();

/// Whether `name` is a standard feature (attributes are features too, but per file).
bool is_standard_feature(std::string_view name);

/// Computes feature tables frame by frame. Frames must be fed in increasing frame order (the
/// `age` of an id counts frames since the first frame it was fed in). Only the requested
/// columns are computed, so selecting on `P.y` costs one copy, not normals and curvature.
///
/// - `P.*` positions, `V.*` velocities (units/s; the frame must carry velocities, as
///   Sequence::frame() guarantees), `speed` = |V|.
/// - `N.*` the frame's normals; for a mesh without normals, area-weighted vertex normals; zero
///   for particles without normals.
/// - `frame`, `time` = frame / fps (seconds).
/// - `age`: the frame's own `age` attribute when it has one (in the file's units; Houdini
///   writes seconds), else frames since the point's id was first fed (vertex index when there
///   are no ids), 0 at its first frame.
/// - `curvature`: signed mean curvature (1/units) by the cotangent Laplacian; meshes only.
/// - `id`: the point's id as a float (exact below 2^24); frames with ids only.
/// - every attribute under its own name.
class FeatureExtractor {
  public:
    /// `fps` converts frames to seconds. `names` restricts the columns computed (in that
    /// order); empty means every standard feature the frame supports plus every attribute.
    explicit FeatureExtractor(double fps = 24.0, std::vector<std::string> names = {});

    /// The feature table of `frame`. `where` names the frame in errors (its file). Throws
    /// mstamp::Error when a requested feature is neither standard nor an attribute of the frame,
    /// when `curvature` is asked of a frame without triangles, when velocities are asked of a
    /// frame without them, or when frames come out of order. `reuse`: a table no longer needed
    /// whose columns' memory the new columns take (their values are never read), so a stream
    /// of frames allocates no new columns.
    FeatureTable extract(const Frame& frame, const std::string& where = "", FeatureTable reuse = {});

    /// The requested names (empty: all).
    const std::vector<std::string>& names() const { return m_names; }

  private:
    void add_column(FeatureTable& table, const Frame& frame, const std::string& name,
                    const std::string& where);
    const std::vector<glm::vec3>& normals(const Frame& frame);
    void ages(const Frame& frame, std::vector<float>& out);
    /// The frame `id` was first fed in, recording `frame` for a new id.
    int birth_of(int64_t id, int frame);

    double m_fps;
    std::vector<std::string> m_names;
    bool m_has_fed = false;
    int m_last_frame = 0;
    int m_first_frame = 0;
    // id -> first frame it was fed in, for every id seen so far: ids from 0 up to a few times
    // the number seen (simulators number their particles densely) in a vector indexed by id,
    // any other in the map. An id in the map stays there.
    std::vector<int> m_dense_birth;  // kUnseen where no id was seen
    std::unordered_map<int64_t, int> m_id_birth;
    size_t m_ids_seen = 0;
    // Normals computed for the frame being extracted (meshes without normals).
    std::vector<glm::vec3> m_normals;
    bool m_normals_ready = false;
    // The column memory of the table given to extract() to reuse.
    std::vector<std::vector<float>> m_spare;
};

}  // namespace mstamp::core
