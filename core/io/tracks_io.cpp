// mstamp.tracks/1 JSON: a deterministic writer and a validating reader.
#include "core/io/tracks_io.h"

#include <atomic>
#include <charconv>
#include <climits>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>
#include <type_traits>

#include <glm/geometric.hpp>
#include <tbb/parallel_pipeline.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_pointer.h"
#include "core/cluster/tracking.h"

namespace mstamp::core {

namespace {

constexpr const char* kFormat = "mstamp.tracks/1";

// ---- writing ----------------------------------------------------------------------------

class Writer {
  public:
    explicit Writer(std::string& out) : m_out(out) {}

    void raw(std::string_view s) { m_out.append(s); }
    void string(const std::string& s) {
        m_out += '"';
        for (char c : s) {
            if (c == '"' || c == '\\') {
                m_out += '\\';
                m_out += c;
            } else if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                m_out += buf;
            } else {
                m_out += c;
            }
        }
        m_out += '"';
    }
    // `what` names the value in an error: a string, or a function making one (built only
    // when the value cannot be written).
    template <typename T, typename What>
    void number(T v, const What& what) {
        if (!std::isfinite(v))
            throw Error(describe(what), "value is not finite and cannot be written as JSON");
        if (v == T(0)) v = T(0);  // no "-0"
        char buf[40];
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        m_out.append(buf, r.ptr);
    }
    void integer(long long v) {
        char buf[24];
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        m_out.append(buf, r.ptr);
    }
    template <typename What>
    void vec3(const glm::vec3& v, const What& what) {
        m_out += '[';
        for (int i = 0; i < 3; ++i) {
            if (i) m_out += ", ";
            number(v[i], what);
        }
        m_out += ']';
    }

  private:
    template <typename What>
    static std::string describe(const What& what) {
        if constexpr (std::is_invocable_v<What>) return what();
        else return std::string(what);
    }

    std::string& m_out;
};

// ---- reading ----------------------------------------------------------------------------

using Json = nlohmann::ordered_json;

/// A JSON object whose keys must each be read exactly once; `done()` rejects the rest.
class Reader {
  public:
    Reader(const Json& j, std::string where, std::string pointer)
        : m_json(j), m_where(std::move(where)), m_pointer(std::move(pointer)) {
        if (!j.is_object()) fail(m_pointer, "expected an object");
    }

    [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
        throw Error(m_where + ":" + (pointer.empty() ? "/" : pointer), message);
    }
    std::string at(const std::string& key) const { return m_pointer + "/" + key; }

    const Json& get(const std::string& key) {
        auto it = m_json.find(key);
        if (it == m_json.end())
            fail(m_pointer.empty() ? "/" : m_pointer, "missing key \"" + key + "\"");
        m_used.insert(key);
        return *it;
    }
    bool has(const std::string& key) const { return m_json.contains(key); }

    /// A finite number (one that also fits a float when `as_float`).
    double number(const std::string& key, bool as_float = false) {
        const Json& v = get(key);
        if (!v.is_number()) fail(at(key), "expected a number");
        return finite(v.get<double>(), at(key), as_float);
    }
    /// An integer that fits an int.
    long long integer(const std::string& key) {
        const Json& v = get(key);
        if (!v.is_number_integer()) fail(at(key), "expected an integer");
        if (v.is_number_unsigned() ? v.get<unsigned long long>() > unsigned(INT_MAX)
                                   : v.get<long long>() < INT_MIN || v.get<long long>() > INT_MAX)
            fail(at(key), "is out of range");
        return v.get<long long>();
    }
    /// An optional boolean: `fallback` when the key is absent.
    bool boolean(const std::string& key, bool fallback) {
        if (!has(key)) return fallback;
        const Json& v = get(key);
        if (!v.is_boolean()) fail(at(key), "expected true or false");
        return v.get<bool>();
    }
    double finite(double v, const std::string& pointer, bool as_float) const {
        if (!std::isfinite(v) || (as_float && !std::isfinite(float(v))))
            fail(pointer, "must be finite");
        return v;
    }
    std::string text(const std::string& key) {
        const Json& v = get(key);
        if (!v.is_string()) fail(at(key), "expected a string");
        return v.get<std::string>();
    }
    glm::vec3 vec3(const std::string& key) {
        const Json& v = get(key);
        if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
            !v[2].is_number())
            fail(at(key), "expected an array of 3 numbers");
        for (size_t i = 0; i < 3; ++i)
            finite(v[i].get<double>(), at(key) + "/" + std::to_string(i), true);
        return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
    }
    std::optional<int> optional_id(const std::string& key) {
        const Json& v = get(key);
        if (v.is_null()) return std::nullopt;
        if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > INT_MAX)
            fail(at(key), "expected a cluster id or null");
        return int(v.get<long long>());
    }

    void done() const {
        for (auto it = m_json.begin(); it != m_json.end(); ++it)
            if (!m_used.count(it.key())) fail(at(it.key()), "unknown key");
    }

  private:
    const Json& m_json;
    std::string m_where;
    std::string m_pointer;
    std::set<std::string> m_used;
};

ClusterSample read_sample(const Json& j, const std::string& where, const std::string& pointer,
                          std::vector<std::string>& feature_names, bool& names_known,
                          bool has_screen) {
    Reader r(j, where, pointer);
    ClusterSample s;
    s.frame = int(r.integer("frame"));
    s.center = r.vec3("center");
    s.radius = float(r.number("radius", true));
    if (!(s.radius >= 0.0f)) r.fail(r.at("radius"), "must be >= 0");
    s.velocity = r.vec3("velocity");
    s.point_velocity = r.vec3("point_velocity");
    s.cluster_velocity = r.vec3("cluster_velocity");
    s.normal = r.vec3("normal");
    // Optional: absent means false. A grace sample may hold no points; every other sample holds
    // at least one.
    s.grace = r.boolean("grace", false);
    const long long count = r.integer("count");
    if (count < (s.grace ? 0 : 1)) r.fail(r.at("count"), s.grace ? "must be >= 0" : "must be >= 1");
    s.count = int(count);
    s.trajectory_curvature = float(r.number("trajectory_curvature", true));
    if (has_screen) {  // written with a camera only
        s.depth = float(r.number("depth", true));
        s.screen_radius = float(r.number("screen_radius", true));
        if (!(s.screen_radius >= 0.0f)) r.fail(r.at("screen_radius"), "must be >= 0");
    }
    const Json& f = r.get("features");
    if (!f.is_object()) r.fail(r.at("features"), "expected an object");
    if (!names_known) {
        for (auto it = f.begin(); it != f.end(); ++it) feature_names.push_back(it.key());
        names_known = true;
    }
    if (f.size() != feature_names.size())
        r.fail(r.at("features"), "expected " + std::to_string(feature_names.size()) +
                                     " features like the first sample, got " +
                                     std::to_string(f.size()));
    size_t i = 0;
    for (auto it = f.begin(); it != f.end(); ++it, ++i) {
        if (it.key() != feature_names[i])
            r.fail(r.at("features") + "/" + it.key(),
                   "expected feature \"" + feature_names[i] +
                       "\" here (features follow the first sample)");
        const std::string fp = r.at("features") + "/" + json_pointer_token(it.key());
        if (!it->is_number()) r.fail(fp, "expected a number");
        s.features.push_back(float(r.finite(it->get<double>(), fp, true)));
    }
    r.done();
    return s;
}

}  // namespace

namespace {

// The text before the first cluster.
void encode_head(const Tracks& tracks, Writer& w) {
    w.raw("{\"format\": ");
    w.string(kFormat);
    w.raw(", \"fps\": ");
    w.number(tracks.fps, "fps");
    w.raw(", \"frames\": [");
    w.integer(tracks.first_frame);
    w.raw(", ");
    w.integer(tracks.last_frame);
    w.raw("],\n \"params\": {\"radius\": ");
    w.number(tracks.params.radius, "params");
    w.raw(", \"tolerance\": ");
    w.number(tracks.params.tolerance, "params");
    w.raw(", \"max_velocity\": ");
    w.number(tracks.params.max_velocity, "params");
    w.raw(", \"velocity\": ");
    w.string(tracks.params.velocity == VelocityMode::Points ? "points" : "cluster");
    w.raw(", \"min_points\": ");
    w.integer(tracks.params.min_points);
    if (tracks.params.grace > 0) {  // absent when 0, so plain runs keep their bytes
        w.raw(", \"grace\": ");
        w.integer(tracks.params.grace);
    }
    if (tracks.params.max_velocity_spread) {  // absent without the bound, likewise
        w.raw(", \"max_velocity_spread\": ");
        w.number(*tracks.params.max_velocity_spread, "params");
    }
    if (const std::optional<ScreenCamera>& cam = tracks.params.screen) {
        // Radii in pixels of this camera: one pose per frame, [position, forward, fov].
        w.raw(", \"camera\": {\"image_height\": ");
        w.integer(cam->image_height);
        w.raw(", \"first_frame\": ");
        w.integer(cam->first_frame);
        w.raw(", \"poses\": [");
        for (size_t i = 0; i < cam->poses.size(); ++i) {
            const ScreenCamera::Pose& q = cam->poses[i];
            w.raw(i ? ", [" : "[");
            const double v[7] = {q.position.x, q.position.y, q.position.z, q.forward.x,
                                 q.forward.y,  q.forward.z,  q.fov_degrees};
            for (int k = 0; k < 7; ++k) {
                if (k) w.raw(", ");
                w.number(v[k], "params camera");
            }
            w.raw("]");
        }
        w.raw("]}");
    }
    w.raw("},\n \"clusters\": [");
}

// Cluster c's text (with the separator before it).
void encode_cluster(const Tracks& tracks, size_t c, Writer& w) {
    const ClusterTrack& t = tracks.clusters[c];
    w.raw(c ? ",\n  {\"id\": " : "\n  {\"id\": ");
    w.integer(t.id);
    w.raw(", \"birth\": ");
    w.integer(t.birth);
    w.raw(", \"death\": ");
    w.integer(t.death);
    w.raw(", \"split_from\": ");
    if (t.split_from)
        w.integer(*t.split_from);
    else
        w.raw("null");
    w.raw(", \"merge_into\": ");
    if (t.merge_into)
        w.integer(*t.merge_into);
    else
        w.raw("null");
    w.raw(",\n   \"samples\": [");
    for (size_t i = 0; i < t.samples.size(); ++i) {
        const ClusterSample& s = t.samples[i];
        auto what = [&] { return "cluster " + std::to_string(t.id) + " frame " + std::to_string(s.frame); };
        w.raw(i ? ",\n    {\"frame\": " : "\n    {\"frame\": ");
        w.integer(s.frame);
        w.raw(", \"center\": ");
        w.vec3(s.center, what);
        w.raw(", \"radius\": ");
        w.number(s.radius, what);
        w.raw(", \"velocity\": ");
        w.vec3(s.velocity, what);
        w.raw(", \"point_velocity\": ");
        w.vec3(s.point_velocity, what);
        w.raw(", \"cluster_velocity\": ");
        w.vec3(s.cluster_velocity, what);
        w.raw(", \"normal\": ");
        w.vec3(s.normal, what);
        if (s.grace) w.raw(", \"grace\": true");
        w.raw(", \"count\": ");
        w.integer(s.count);
        w.raw(", \"trajectory_curvature\": ");
        w.number(s.trajectory_curvature, what);
        if (tracks.params.screen) {
            w.raw(", \"depth\": ");
            w.number(s.depth, what);
            w.raw(", \"screen_radius\": ");
            w.number(s.screen_radius, what);
        }
        w.raw(", \"features\": {");
        MSTAMP_CHECK(s.features.size() == tracks.feature_names.size());
        for (size_t f = 0; f < s.features.size(); ++f) {
            if (f) w.raw(", ");
            w.string(tracks.feature_names[f]);
            w.raw(": ");
            w.number(s.features[f], [&] { return what() + " feature " + tracks.feature_names[f]; });
        }
        w.raw("}}");
    }
    w.raw("]}");
}

// Clusters are encoded in runs of about this many samples (some 300 kB of text).
constexpr size_t kRunSamples = 1024;

}  // namespace

void encode_tracks_in_pieces(const Tracks& tracks, const std::function<void(std::string_view)>& emit) {
    std::string head;
    Writer hw(head);
    encode_head(tracks, hw);
    emit(head);
    // Runs of whole clusters, cut by sample count alone (so the same for any thread count),
    // encoded in parallel and emitted in order. A run that meets a value JSON cannot hold
    // keeps the error; the first such run in order stops the emitting and the making of runs,
    // and its error is thrown once the pipeline is done: the same error whatever the threads.
    // (Nothing is thrown inside the pipeline: TBB would drop the runs in flight unfreed.)
    struct Run {
        size_t begin = 0, end = 0;
        std::string text;
        std::exception_ptr error;
    };
    size_t next = 0;
    std::atomic<bool> failed{false};
    std::exception_ptr first_error;
    tbb::parallel_pipeline(
        8,
        tbb::make_filter<void, std::shared_ptr<Run>>(
            tbb::filter_mode::serial_in_order,
            [&](tbb::flow_control& fc) -> std::shared_ptr<Run> {
                if (next == tracks.clusters.size() || failed.load(std::memory_order_relaxed)) {
                    fc.stop();
                    return nullptr;
                }
                auto run = std::make_shared<Run>();
                run->begin = next;
                size_t samples = 0;
                while (next < tracks.clusters.size() && samples < kRunSamples)
                    samples += tracks.clusters[next++].samples.size() + 1;
                run->end = next;
                return run;
            }) &
            tbb::make_filter<std::shared_ptr<Run>, std::shared_ptr<Run>>(
                tbb::filter_mode::parallel,
                [&](std::shared_ptr<Run> run) {
                    try {
                        Writer w(run->text);
                        for (size_t c = run->begin; c < run->end; ++c) encode_cluster(tracks, c, w);
                    } catch (...) {
                        run->error = std::current_exception();
                    }
                    return run;
                }) &
            tbb::make_filter<std::shared_ptr<Run>, void>(
                tbb::filter_mode::serial_in_order, [&](std::shared_ptr<Run> run) {
                    if (failed.load(std::memory_order_relaxed)) return;
                    try {
                        if (run->error) std::rethrow_exception(run->error);
                        emit(run->text);
                    } catch (...) {
                        first_error = std::current_exception();
                        failed.store(true, std::memory_order_relaxed);
                    }
                }));
    if (first_error) std::rethrow_exception(first_error);
    emit(tracks.clusters.empty() ? "]}\n" : "\n ]}\n");
}

std::string encode_tracks(const Tracks& tracks) {
    std::string text;
    encode_tracks_in_pieces(tracks, [&](std::string_view piece) { text.append(piece); });
    return text;
}

void write_tracks(const std::string& path, const Tracks& tracks) {
    // Pieces go out as they are made: writing (the kernel's copy into new page-cache pages)
    // overlaps the encoding of later runs, and no buffer grows to the whole text. A value that
    // cannot be written stops it, and write_file_atomically removes the partial file.
    write_file_atomically(path, [&](std::ostream& os) {
        encode_tracks_in_pieces(tracks, [&](std::string_view piece) {
            os.write(piece.data(), std::streamsize(piece.size()));
        });
    });
}

Tracks parse_tracks(const std::string& text, const std::string& where) {
    Json root;
    try {
        root = Json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // syntax, or a number out of range (1e400)
        throw Error(where, std::string("invalid JSON: ") + e.what());
    }
    Reader r(root, where, "");
    Tracks tracks;
    if (r.text("format") != kFormat) r.fail("/format", std::string("expected \"") + kFormat + "\"");
    tracks.fps = r.number("fps");
    if (!(tracks.fps > 0.0)) r.fail("/fps", "must be > 0");
    const Json& frames = r.get("frames");
    if (!frames.is_array() || frames.size() != 2 || !frames[0].is_number_integer() ||
        !frames[1].is_number_integer())
        r.fail("/frames", "expected [first, last] frame numbers");
    tracks.first_frame = frames[0].get<int>();
    tracks.last_frame = frames[1].get<int>();
    if (tracks.last_frame < tracks.first_frame - 1)
        r.fail("/frames", "last frame is before the first");

    Reader p(r.get("params"), where, "/params");
    tracks.params.radius = p.number("radius");
    tracks.params.tolerance = p.number("tolerance");
    tracks.params.max_velocity = p.number("max_velocity");
    const std::string mode = p.text("velocity");
    if (mode == "points")
        tracks.params.velocity = VelocityMode::Points;
    else if (mode == "cluster")
        tracks.params.velocity = VelocityMode::Cluster;
    else
        p.fail("/params/velocity", "expected \"points\" or \"cluster\", got \"" + mode + "\"");
    tracks.params.min_points = int(p.integer("min_points"));
    if (p.has("grace")) {
        const long long grace = p.integer("grace");
        if (grace < 0 || grace > 1000000) p.fail("/params/grace", "must be in [0, 1000000] frames");
        tracks.params.grace = int(grace);
    }
    if (p.has("max_velocity_spread"))
        tracks.params.max_velocity_spread = p.number("max_velocity_spread");
    if (p.has("camera")) {
        Reader c(p.get("camera"), where, "/params/camera");
        ScreenCamera cam;
        const long long height = c.integer("image_height");
        if (height < 1 || height > 1000000) c.fail("/params/camera/image_height", "must be in [1, 1000000]");
        cam.image_height = int(height);
        cam.first_frame = int(c.integer("first_frame"));
        const Json& poses = c.get("poses");
        if (!poses.is_array() || poses.empty())
            c.fail("/params/camera/poses", "expected a non-empty array");
        for (size_t i = 0; i < poses.size(); ++i) {
            const std::string pp = "/params/camera/poses/" + std::to_string(i);
            const Json& q = poses[i];
            if (!q.is_array() || q.size() != 7)
                c.fail(pp, "expected [x, y, z, forward x, y, z, fov degrees]");
            double v[7];
            for (size_t k = 0; k < 7; ++k) {
                if (!q[k].is_number()) c.fail(pp + "/" + std::to_string(k), "expected a number");
                v[k] = c.finite(q[k].get<double>(), pp + "/" + std::to_string(k), false);
            }
            ScreenCamera::Pose pose;
            pose.position = glm::dvec3(v[0], v[1], v[2]);
            pose.forward = glm::dvec3(v[3], v[4], v[5]);
            pose.fov_degrees = v[6];
            const double len = glm::length(pose.forward);
            if (!(std::abs(len - 1.0) < 1e-6)) c.fail(pp, "the forward direction must be a unit vector");
            if (!(pose.fov_degrees > 0.0 && pose.fov_degrees < 180.0))
                c.fail(pp + "/6", "the field of view must be in (0, 180) degrees");
            cam.poses.push_back(pose);
        }
        c.done();
        tracks.params.screen = std::move(cam);
    }
    p.done();
    validate_cluster_params(tracks.params, where + ":/params");

    const Json& clusters = r.get("clusters");
    if (!clusters.is_array()) r.fail("/clusters", "expected an array");
    bool names_known = false;
    std::set<int> ids;
    std::vector<std::pair<std::string, int>> references;  // (pointer, id)
    for (size_t c = 0; c < clusters.size(); ++c) {
        const std::string ptr = "/clusters/" + std::to_string(c);
        Reader cr(clusters[c], where, ptr);
        ClusterTrack t;
        t.id = int(cr.integer("id"));
        if (t.id < 0) cr.fail(ptr + "/id", "must be >= 0");
        if (!tracks.clusters.empty() && t.id <= tracks.clusters.back().id)
            cr.fail(ptr + "/id", "ids must increase, got " + std::to_string(t.id) + " after " +
                                     std::to_string(tracks.clusters.back().id));
        t.birth = int(cr.integer("birth"));
        t.death = int(cr.integer("death"));
        if (t.birth < tracks.first_frame || t.birth > tracks.last_frame)
            cr.fail(ptr + "/birth", "outside the frames [" + std::to_string(tracks.first_frame) +
                                        ", " + std::to_string(tracks.last_frame) + "]");
        if (t.death < t.birth || t.death > tracks.last_frame)
            cr.fail(ptr + "/death", "must lie in [birth, last frame]");
        t.split_from = cr.optional_id("split_from");
        t.merge_into = cr.optional_id("merge_into");
        if (t.split_from) references.push_back({ptr + "/split_from", *t.split_from});
        if (t.merge_into) references.push_back({ptr + "/merge_into", *t.merge_into});
        const Json& samples = cr.get("samples");
        if (!samples.is_array()) cr.fail(ptr + "/samples", "expected an array");
        if (samples.size() != size_t(t.death - t.birth + 1))
            cr.fail(ptr + "/samples", "expected " + std::to_string(t.death - t.birth + 1) +
                                          " samples (one per frame of the life), got " +
                                          std::to_string(samples.size()));
        for (size_t i = 0; i < samples.size(); ++i) {
            const std::string sp = ptr + "/samples/" + std::to_string(i);
            ClusterSample s = read_sample(samples[i], where, sp, tracks.feature_names, names_known,
                                          tracks.params.screen.has_value());
            if (s.frame != t.birth + int(i))
                cr.fail(sp + "/frame", "expected frame " + std::to_string(t.birth + int(i)) +
                                           ", got " + std::to_string(s.frame));
            t.samples.push_back(std::move(s));
        }
        cr.done();
        ids.insert(t.id);
        tracks.clusters.push_back(std::move(t));
    }
    for (const auto& [ptr, id] : references)
        if (!ids.count(id)) r.fail(ptr, "no cluster has id " + std::to_string(id));
    r.done();
    return tracks;
}

Tracks read_tracks(const std::string& path) { return parse_tracks(read_file(path), path); }

}  // namespace mstamp::core
