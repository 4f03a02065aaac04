// mstamp.stamps/1 JSON: a hand-written writer for stable bytes and speed, nlohmann-json for
// reading with located errors.
#include "stamps/stamps_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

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

const Json& member(const Json& obj, const char* key, const std::string& where, const std::string& pointer) {
    auto it = obj.find(key);
    if (it == obj.end()) fail(where, pointer, std::string("missing \"") + key + "\"");
    return *it;
}

double number(const Json& j, const std::string& where, const std::string& pointer) {
    if (!j.is_number()) fail(where, pointer, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, pointer, "must be finite");
    return v;
}

int integer(const Json& j, const std::string& where, const std::string& pointer) {
    if (!j.is_number_integer()) fail(where, pointer, "must be an integer");
    return j.get<int>();
}

std::string string(const Json& j, const std::string& where, const std::string& pointer) {
    if (!j.is_string()) fail(where, pointer, "must be a string");
    return j.get<std::string>();
}

void vector_of(const Json& j, float* out, size_t n, const std::string& where, const std::string& pointer) {
    if (!j.is_array() || j.size() != n) fail(where, pointer, "must be an array of " + std::to_string(n) + " numbers");
    for (size_t i = 0; i < n; ++i) out[i] = float(number(j[i], where, pointer + "/" + std::to_string(i)));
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
    } catch (const Json::parse_error& e) {
        throw Error(where, std::string("not valid JSON: ") + e.what());
    }
    if (!doc.is_object()) fail(where, "", "must be a JSON object");
    const std::string format = string(member(doc, "format", where, ""), where, "/format");
    if (format != "mstamp.stamps/1") fail(where, "/format", "expected \"mstamp.stamps/1\", got \"" + format + "\"");
    StampSet set;
    set.fps = number(member(doc, "fps", where, ""), where, "/fps");
    if (!(set.fps > 0)) fail(where, "/fps", "must be > 0");
    const Json& frames = member(doc, "frames", where, "");
    if (!frames.is_array()) fail(where, "/frames", "must be an array");
    for (size_t fi = 0; fi < frames.size(); ++fi) {
        const std::string fp = "/frames/" + std::to_string(fi);
        const Json& fj = frames[fi];
        if (!fj.is_object()) fail(where, fp, "must be an object");
        StampFrame frame;
        frame.frame = integer(member(fj, "frame", where, fp), where, fp + "/frame");
        frame.first = uint32_t(set.stamps.size());
        if (!set.frames.empty() && frame.frame <= set.frames.back().frame)
            fail(where, fp + "/frame", "frames must be in increasing order");
        const Json& stamps = member(fj, "stamps", where, fp);
        if (!stamps.is_array()) fail(where, fp + "/stamps", "must be an array");
        for (size_t si = 0; si < stamps.size(); ++si) {
            const std::string sp = fp + "/stamps/" + std::to_string(si);
            const Json& sj = stamps[si];
            if (!sj.is_object()) fail(where, sp, "must be an object");
            StampInstance s;
            s.id = integer(member(sj, "id", where, sp), where, sp + "/id");
            s.cluster = integer(member(sj, "cluster", where, sp), where, sp + "/cluster");
            s.layer = set.intern(string(member(sj, "layer", where, sp), where, sp + "/layer"));
            s.brush = set.intern(string(member(sj, "brush", where, sp), where, sp + "/brush"));
            s.clip = set.intern(string(member(sj, "clip", where, sp), where, sp + "/clip"));
            s.clip_time = number(member(sj, "clip_time", where, sp), where, sp + "/clip_time");
            vector_of(member(sj, "position", where, sp), &s.position.x, 3, where, sp + "/position");
            float q[4];
            vector_of(member(sj, "orientation", where, sp), q, 4, where, sp + "/orientation");
            s.orientation = glm::quat(q[0], q[1], q[2], q[3]);
            vector_of(member(sj, "scale", where, sp), &s.scale.x, 3, where, sp + "/scale");
            s.opacity = float(number(member(sj, "opacity", where, sp), where, sp + "/opacity"));
            const Json& params = member(sj, "params", where, sp);
            if (!params.is_object()) fail(where, sp + "/params", "must be an object");
            std::vector<std::pair<std::string, double>> named;
            for (auto it = params.begin(); it != params.end(); ++it)
                named.emplace_back(it.key(), number(it.value(), where, sp + "/params/" + it.key()));
            std::sort(named.begin(), named.end());
            s.params_begin = uint32_t(set.params.size());
            s.params_count = uint32_t(named.size());
            for (const auto& [name, value] : named) set.params.push_back({set.intern(name), value});
            vector_of(member(sj, "tint", where, sp), &s.tint.x, 3, where, sp + "/tint");
            for (auto it = sj.begin(); it != sj.end(); ++it) {
                static const char* const known[] = {"id", "cluster", "layer", "brush", "clip", "clip_time", "position",
                                                    "orientation", "scale", "opacity", "params", "tint"};
                if (std::find(std::begin(known), std::end(known), it.key()) == std::end(known))
                    fail(where, sp + "/" + it.key(), "unknown key");
            }
            set.stamps.push_back(s);
        }
        frame.count = uint32_t(set.stamps.size() - frame.first);
        set.frames.push_back(frame);
    }
    return set;
}

void write_stamps(const std::string& path, const StampSet& set) {
    const std::string text = encode_stamps(set);
    core::write_file_atomically(path, [&](std::ostream& out) { out.write(text.data(), std::streamsize(text.size())); });
}

StampSet read_stamps(const std::string& path) { return parse_stamps(core::read_file(path), path); }

}  // namespace mstamp::stamps
