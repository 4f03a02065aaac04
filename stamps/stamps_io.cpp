// mstamp.stamps/1 JSON: a hand-written writer for stable bytes and speed, nlohmann-json for
// reading with located errors.
#include "stamps/stamps_io.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_pointer.h"

namespace mstamp::stamps {

namespace {

template <typename T>
void put_number(std::string& out, T v) {
    if (v == T(0)) v = T(0);  // no "-0"
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void put_string(std::string& out, const std::string& s) {
    out += '"';
    for (const char c : s) {
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            case '\r': out += "\\r"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(c));
                    out += buf;
                } else {
                    out += c;
                }
        }
    }
    out += '"';
}

void put_vec(std::string& out, const float* v, int n) {
    out += '[';
    for (int i = 0; i < n; ++i) {
        if (i) out += ", ";
        put_number(out, v[i]);
    }
    out += ']';
}

using Json = nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& pointer, const std::string& message) {
    throw Error(pointer.empty() ? where : where + ": " + pointer, message);
}

/// One JSON object of a stamps file: each key is read at most once through required() or
/// optional(), and finish() rejects every key nobody read. A new optional stamp field is one
/// `if (const Json* v = r.optional("name"))` line and its check.
class ObjectReader {
  public:
    ObjectReader(const Json& j, const std::string& where, std::string pointer)
        : m_json(j), m_where(where), m_pointer(std::move(pointer)) {
        if (!j.is_object()) fail(m_where, m_pointer, "must be an object");
    }
    const std::string& where() const { return m_where; }
    std::string at(const std::string& key) const {
        return m_pointer + "/" + core::json_pointer_token(key);
    }
    const Json& required(const char* key) {
        const Json* v = optional(key);
        if (!v) fail(m_where, m_pointer, std::string("missing \"") + key + "\"");
        return *v;
    }
    const Json* optional(const char* key) {
        auto it = m_json.find(key);
        if (it == m_json.end()) return nullptr;
        m_used.push_back(key);
        return &*it;
    }
    void finish() const {
        for (auto it = m_json.begin(); it != m_json.end(); ++it)
            if (std::find(m_used.begin(), m_used.end(), it.key()) == m_used.end())
                fail(m_where, at(it.key()), "unknown key");
    }

  private:
    const Json& m_json;
    const std::string& m_where;
    std::string m_pointer;
    std::vector<std::string> m_used;
};

/// A finite number (finite as a float too when `as_float`).
double number(const Json& j, const std::string& where, const std::string& pointer,
              bool as_float = false) {
    if (!j.is_number()) fail(where, pointer, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v) || (as_float && !std::isfinite(float(v))))
        fail(where, pointer, "must be finite");
    return v;
}

int integer(const Json& j, const std::string& where, const std::string& pointer,
            long long lo = INT_MIN) {
    if (!j.is_number_integer()) fail(where, pointer, "must be an integer");
    const bool fits = j.is_number_unsigned()
                          ? j.get<unsigned long long>() <= unsigned(INT_MAX)
                          : j.get<long long>() >= INT_MIN && j.get<long long>() <= INT_MAX;
    if (!fits || j.get<long long>() < lo)
        fail(where, pointer, "must be an integer >= " + std::to_string(lo));
    return j.get<int>();
}

std::string string(const Json& j, const std::string& where, const std::string& pointer,
                   bool allow_empty = true) {
    if (!j.is_string()) fail(where, pointer, "must be a string");
    std::string v = j.get<std::string>();
    if (v.empty() && !allow_empty) fail(where, pointer, "must not be empty");
    return v;
}

void vector_of(const Json& j, float* out, size_t n, const std::string& where, const std::string& pointer) {
    if (!j.is_array() || j.size() != n) fail(where, pointer, "must be an array of " + std::to_string(n) + " numbers");
    for (size_t i = 0; i < n; ++i)
        out[i] = float(number(j[i], where, pointer + "/" + std::to_string(i), true));
}

/// One stamp, every value checked for type and range.
StampInstance read_stamp(const Json& j, const std::string& where, const std::string& sp,
                         StampSet& set) {
    ObjectReader r(j, where, sp);
    StampInstance s;
    s.id = integer(r.required("id"), where, sp + "/id", 0);
    s.cluster = integer(r.required("cluster"), where, sp + "/cluster", 0);
    s.layer = set.intern(string(r.required("layer"), where, sp + "/layer", false));
    s.brush = set.intern(string(r.required("brush"), where, sp + "/brush", false));
    s.clip = set.intern(string(r.required("clip"), where, sp + "/clip"));
    s.clip_time = number(r.required("clip_time"), where, sp + "/clip_time");
    vector_of(r.required("position"), &s.position.x, 3, where, sp + "/position");
    float q[4];
    vector_of(r.required("orientation"), q, 4, where, sp + "/orientation");
    double norm_sq = 0;
    for (const float c : q) norm_sq += double(c) * double(c);
    const double norm = std::sqrt(norm_sq);
    if (!(std::abs(norm - 1.0) <= 1e-3))
        fail(where, sp + "/orientation",
             "must be a unit quaternion [w, x, y, z], has length " + std::to_string(norm));
    s.orientation = glm::quat(q[0], q[1], q[2], q[3]);
    vector_of(r.required("scale"), &s.scale.x, 3, where, sp + "/scale");
    for (int i = 0; i < 3; ++i)
        if (!(s.scale[i] > 0)) fail(where, sp + "/scale/" + std::to_string(i), "must be > 0");
    s.opacity = float(number(r.required("opacity"), where, sp + "/opacity"));
    if (!(s.opacity >= 0 && s.opacity <= 1)) fail(where, sp + "/opacity", "must be in [0, 1]");
    const Json& params = r.required("params");
    if (!params.is_object()) fail(where, sp + "/params", "must be an object");
    std::vector<std::pair<std::string, double>> named;
    for (auto it = params.begin(); it != params.end(); ++it) {
        const std::string pp = sp + "/params/" + core::json_pointer_token(it.key());
        if (it.key().empty()) fail(where, pp, "a parameter needs a name");
        named.emplace_back(it.key(), number(it.value(), where, pp));
    }
    std::sort(named.begin(), named.end());
    s.params_begin = uint32_t(set.params.size());
    s.params_count = uint32_t(named.size());
    for (const auto& [name, value] : named) set.params.push_back({set.intern(name), value});
    vector_of(r.required("tint"), &s.tint.x, 3, where, sp + "/tint");
    for (int i = 0; i < 3; ++i)
        if (!(s.tint[i] >= 0)) fail(where, sp + "/tint/" + std::to_string(i), "must be >= 0");
    // Extensions of mstamp.stamps/1, absent when unused: morph weights and a clip blend.
    if (const Json* morph = r.optional("morph")) {
        if (!morph->is_object()) fail(where, sp + "/morph", "must be an object");
        named.clear();
        for (auto it = morph->begin(); it != morph->end(); ++it) {
            const std::string mp = sp + "/morph/" + core::json_pointer_token(it.key());
            if (it.key().empty()) fail(where, mp, "a morph target needs a name (or #INDEX)");
            named.emplace_back(it.key(), number(it.value(), where, mp));
        }
        std::sort(named.begin(), named.end());
        s.morph_begin = uint32_t(set.morphs.size());
        s.morph_count = uint32_t(named.size());
        for (const auto& [name, value] : named) set.morphs.push_back({set.intern(name), value});
    }
    if (const Json* blend = r.optional("blend")) {
        const std::string bp = sp + "/blend";
        ObjectReader b(*blend, where, bp);
        s.blend_clip = set.intern(string(b.required("clip"), where, bp + "/clip", false));
        s.blend_clip_time = number(b.required("clip_time"), where, bp + "/clip_time");
        s.blend_weight = float(number(b.required("weight"), where, bp + "/weight"));
        if (!(s.blend_weight >= 0 && s.blend_weight < 1)) fail(where, bp + "/weight", "must be in [0, 1)");
        b.finish();
    }
    r.finish();
    return s;
}

}  // namespace

std::string encode_stamps(const StampSet& set) {
    std::string out;
    out.reserve(256 + set.instance_count() * 300);
    out += "{\"format\": \"mstamp.stamps/1\", \"fps\": ";
    put_number(out, set.fps);
    out += ",\n \"frames\": [";
    for (size_t fi = 0; fi < set.frames.size(); ++fi) {
        const StampFrame& f = set.frames[fi];
        out += fi ? ",\n  " : "\n  ";
        out += "{\"frame\": ";
        put_number(out, f.frame);
        out += ", \"stamps\": [";
        const std::span<const StampInstance> stamps = set.stamps_of(f);
        for (size_t si = 0; si < stamps.size(); ++si) {
            const StampInstance& s = stamps[si];
            out += si ? ",\n   " : "\n   ";
            out += "{\"id\": ";
            put_number(out, s.id);
            out += ", \"cluster\": ";
            put_number(out, s.cluster);
            out += ", \"layer\": ";
            put_string(out, set.name(s.layer));
            out += ", \"brush\": ";
            put_string(out, set.name(s.brush));
            out += ", \"clip\": ";
            put_string(out, set.name(s.clip));
            out += ", \"clip_time\": ";
            put_number(out, s.clip_time);
            out += ", \"position\": ";
            put_vec(out, &s.position.x, 3);
            const float q[4] = {s.orientation.w, s.orientation.x, s.orientation.y, s.orientation.z};
            out += ", \"orientation\": ";
            put_vec(out, q, 4);
            out += ", \"scale\": ";
            put_vec(out, &s.scale.x, 3);
            out += ", \"opacity\": ";
            put_number(out, s.opacity);
            out += ", \"params\": {";
            const std::span<const StampParam> params = set.params_of(s);
            for (size_t pi = 0; pi < params.size(); ++pi) {
                if (pi) out += ", ";
                put_string(out, set.name(params[pi].name));
                out += ": ";
                put_number(out, params[pi].value);
            }
            out += "}, \"tint\": ";
            put_vec(out, &s.tint.x, 3);
            if (s.morph_count) {
                out += ", \"morph\": {";
                const std::span<const StampParam> morphs = set.morphs_of(s);
                for (size_t mi = 0; mi < morphs.size(); ++mi) {
                    if (mi) out += ", ";
                    put_string(out, set.name(morphs[mi].name));
                    out += ": ";
                    put_number(out, morphs[mi].value);
                }
                out += '}';
            }
            if (s.blend_clip) {
                out += ", \"blend\": {\"clip\": ";
                put_string(out, set.name(s.blend_clip));
                out += ", \"clip_time\": ";
                put_number(out, s.blend_clip_time);
                out += ", \"weight\": ";
                put_number(out, s.blend_weight);
                out += '}';
            }
            out += '}';
        }
        out += stamps.empty() ? "]}" : "\n  ]}";
    }
    out += set.frames.empty() ? "]}\n" : "\n ]}\n";
    return out;
}

StampSet parse_stamps(const std::string& text, const std::string& where) {
    Json doc;
    try {
        doc = Json::parse(text);
    } catch (const Json::exception& e) {  // syntax, or a number out of range (1e400)
        throw Error(where, std::string("not valid JSON: ") + e.what());
    }
    if (!doc.is_object()) fail(where, "", "must be a JSON object");
    ObjectReader root(doc, where, "");
    const std::string format = string(root.required("format"), where, "/format");
    if (format != "mstamp.stamps/1") fail(where, "/format", "expected \"mstamp.stamps/1\", got \"" + format + "\"");
    StampSet set;
    set.fps = number(root.required("fps"), where, "/fps");
    if (!(set.fps > 0)) fail(where, "/fps", "must be > 0");
    const Json& frames = root.required("frames");
    if (!frames.is_array()) fail(where, "/frames", "must be an array");
    root.finish();
    std::vector<int> ids;
    for (size_t fi = 0; fi < frames.size(); ++fi) {
        const std::string fp = "/frames/" + std::to_string(fi);
        ObjectReader fr(frames[fi], where, fp);
        StampFrame frame;
        frame.frame = integer(fr.required("frame"), where, fp + "/frame");
        frame.first = uint32_t(set.stamps.size());
        if (!set.frames.empty() && frame.frame <= set.frames.back().frame)
            fail(where, fp + "/frame", "frames must be in increasing order");
        const Json& stamps = fr.required("stamps");
        if (!stamps.is_array()) fail(where, fp + "/stamps", "must be an array");
        fr.finish();
        ids.clear();
        for (size_t si = 0; si < stamps.size(); ++si) {
            const std::string sp = fp + "/stamps/" + std::to_string(si);
            const StampInstance s = read_stamp(stamps[si], where, sp, set);
            ids.push_back(s.id);
            set.stamps.push_back(s);
        }
        // Stamp ids are unique within a frame (one stamp per id and frame).
        std::sort(ids.begin(), ids.end());
        if (auto dup = std::adjacent_find(ids.begin(), ids.end()); dup != ids.end()) {
            for (size_t si = 0, seen = 0; si < stamps.size(); ++si)
                if (set.stamps[frame.first + si].id == *dup && seen++ == 1)
                    fail(where, fp + "/stamps/" + std::to_string(si) + "/id",
                         "stamp id " + std::to_string(*dup) + " appears twice in this frame");
        }
        frame.count = uint32_t(set.stamps.size() - frame.first);
        set.frames.push_back(frame);
    }
    return set;
}

void check_stamp_names(const StampSet& set, const KnownBrushes& known, const std::string& where) {
    for (size_t fi = 0; fi < set.frames.size(); ++fi) {
        const std::span<const StampInstance> stamps = set.stamps_of(set.frames[fi]);
        for (size_t si = 0; si < stamps.size(); ++si) {
            const StampInstance& s = stamps[si];
            const std::string sp =
                "/frames/" + std::to_string(fi) + "/stamps/" + std::to_string(si);
            auto list = [](const auto& names) {
                std::string out;
                for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
                return out.empty() ? std::string("none") : out;
            };
            auto layer = known.find(set.name(s.layer));
            if (layer == known.end()) {
                std::vector<std::string> names;
                for (const auto& [name, _] : known) names.push_back(name);
                fail(where, sp + "/layer",
                     "no layer '" + set.name(s.layer) +
                         "' in the scene (its layers: " + list(names) + ")");
            }
            auto brush = layer->second.find(set.name(s.brush));
            if (brush == layer->second.end()) {
                std::vector<std::string> names;
                for (const auto& [name, _] : layer->second) names.push_back(name);
                fail(where, sp + "/brush",
                     "brush '" + set.name(s.brush) + "' is not a brush of layer '" +
                         set.name(s.layer) + "' (its brushes: " + list(names) + ")");
            }
            const std::vector<std::string>& clips = brush->second;
            if (s.clip != 0 &&
                std::find(clips.begin(), clips.end(), set.name(s.clip)) == clips.end())
                fail(where, sp + "/clip",
                     "brush '" + set.name(s.brush) + "' has no clip '" + set.name(s.clip) +
                         "' (its clips: " + list(clips) + ")");
            if (s.blend_clip != 0 &&
                std::find(clips.begin(), clips.end(), set.name(s.blend_clip)) == clips.end())
                fail(where, sp + "/blend/clip",
                     "brush '" + set.name(s.brush) + "' has no clip '" + set.name(s.blend_clip) +
                         "' (its clips: " + list(clips) + ")");
        }
    }
}

void check_stamp_shapes(const StampSet& set, const KnownShapes& known, const std::string& where) {
    for (size_t fi = 0; fi < set.frames.size(); ++fi) {
        const std::span<const StampInstance> stamps = set.stamps_of(set.frames[fi]);
        for (size_t si = 0; si < stamps.size(); ++si) {
            const StampInstance& s = stamps[si];
            auto layer = known.find(set.name(s.layer));
            if (layer == known.end()) continue;  // check_stamp_names reports it
            auto brush = layer->second.find(set.name(s.brush));
            if (brush == layer->second.end()) continue;
            const std::string sp = "/frames/" + std::to_string(fi) + "/stamps/" + std::to_string(si);
            auto list = [](const std::vector<std::string>& names) {
                std::string out;
                for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
                return out.empty() ? std::string("none") : out;
            };
            const BrushShapeNames& b = brush->second;
            for (const StampParam& p : set.params_of(s)) {
                const std::string& name = set.name(p.name);
                if (std::find(b.params.begin(), b.params.end(), name) == b.params.end())
                    fail(where, sp + "/params/" + core::json_pointer_token(name),
                         "brush '" + set.name(s.brush) + "' has no parameter '" + name + "' (its parameters: " +
                             list(b.params) + ")");
            }
            for (const StampParam& m : set.morphs_of(s)) {
                const std::string& name = set.name(m.name);
                bool found = std::find(b.morph_targets.begin(), b.morph_targets.end(), name) != b.morph_targets.end();
                if (!found && name.size() > 1 && name[0] == '#') {
                    const std::string digits = name.substr(1);
                    found = digits.find_first_not_of("0123456789") == std::string::npos && digits.size() < 9 &&
                            std::stoul(digits) < b.morph_targets.size();
                }
                if (!found)
                    fail(where, sp + "/morph/" + core::json_pointer_token(name),
                         "brush '" + set.name(s.brush) + "' has no morph target '" + name + "' (its targets: " +
                             list(b.morph_targets) + ", or #INDEX below " + std::to_string(b.morph_targets.size()) +
                             ")");
            }
        }
    }
}

void write_stamps(const std::string& path, const StampSet& set) {
    const std::string text = encode_stamps(set);
    core::write_file_atomically(path, [&](std::ostream& out) { out.write(text.data(), std::streamsize(text.size())); });
}

StampSet read_stamps(const std::string& path) { return parse_stamps(core::read_file(path), path); }

}  // namespace mstamp::stamps
