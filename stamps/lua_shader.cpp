// The motion-shader runtime: per cluster, run the chunk in a fresh environment, read
// head/tail, call shade(cluster, stamp) for each frame in order and collect the stamp.
#include "stamps/lua_shader.h"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>
#include <type_traits>

#include <lua.hpp>

#include "stamps/lua_cluster.h"
#include "stamps/lua_math.h"
#include "stamps/lua_stamp.h"

namespace mstamp::stamps {

struct ShaderRuntime::State {
    explicit State(const ShaderLayer& layer)
        : sandbox(layer.limits),
          directory(layer.peers.empty()
                        ? std::vector<std::pair<std::string, const core::Tracks*>>{{layer.name,
                                                                                    layer.tracks}}
                        : layer.peers,
                    layer.name),
          index(directory.own()) {}
    LuaSandbox sandbox;
    lua::LayerDirectory directory;
    const lua::TrackIndex& index;
    lua::StampSlot slot;
    const BrushCatalog* brushes = nullptr;
    double fps = 24.0;
    int chunk_ref = LUA_NOREF;
    int cluster_ref = LUA_NOREF;
    int stamp_ref = LUA_NOREF;
    int shade_line = 0;
    /// Per scene parameter (ShaderLayer::params order): whether the script has read it.
    std::vector<bool> params_read;
    /// The frame's stamp.params and stamp.morph, as collected (kept to reuse their memory).
    std::vector<std::pair<std::string, double>> frame_params, frame_morphs;
};

namespace {

using State = ShaderRuntime::State;

State* state_of(lua_State* L) { return static_cast<State*>(lua_touserdata(L, lua_upvalueindex(1))); }

const BrushInfo* brush_arg(lua_State* L, State* s, int index, const char* fn) {
    if (lua_type(L, index) != LUA_TSTRING)
        raise_script_error(L, "%s: brush name must be a string, got %s", fn, lua::type_name(L, index));
    const char* name = lua_tostring(L, index);
    const BrushInfo* b = s->brushes->find(name);
    if (!b) {
        lua::push_brush_names(L, *s->brushes);
        raise_script_error(L, "%s: unknown brush '%s' (the layer has: %s)", fn, name, lua_tostring(L, -1));
    }
    return b;
}

const ClipInfo* clip_arg(lua_State* L, State* s, const char* fn) {
    const BrushInfo* b = brush_arg(L, s, 1, fn);
    if (lua_type(L, 2) != LUA_TSTRING)
        raise_script_error(L, "%s: clip name must be a string, got %s", fn, lua::type_name(L, 2));
    const char* name = lua_tostring(L, 2);
    const ClipInfo* c = b->clip(name);
    if (!c) {
        luaL_Buffer buf;
        luaL_buffinit(L, &buf);
        for (size_t i = 0; i < b->clips.size(); ++i) {
            if (i) luaL_addstring(&buf, ", ");
            luaL_addstring(&buf, b->clips[i].name.c_str());
        }
        luaL_pushresult(&buf);
        raise_script_error(L, "%s: unknown clip '%s' of brush '%s' (it has: %s)", fn, name, b->name.c_str(),
                           lua_tostring(L, -1));
    }
    return c;
}

int l_brush_radius(lua_State* L) {
    lua_pushnumber(L, brush_arg(L, state_of(L), 1, "brush_radius")->radius);
    return 1;
}
int l_clip_seconds(lua_State* L) {
    lua_pushnumber(L, clip_arg(L, state_of(L), "clip_seconds")->duration_seconds);
    return 1;
}
int l_clip_frames(lua_State* L) {
    State* s = state_of(L);
    lua_pushinteger(L, clip_frame_count(*clip_arg(L, s, "clip_frames"), s->fps));
    return 1;
}

// The `params` proxy: a userdata whose __index is a cache table holding the values read so
// far; a miss there calls params_first_read, which marks the name read (through its position,
// upvalue 3), copies the value from the values table (upvalue 2) into the cache and returns
// it, so later reads of that name take Lua's plain table path. The proxy is a userdata, not a
// table, so rawset cannot write into it behind __newindex (it lives as long as the Lua state,
// across clusters: a write would leak into the clusters shaded after it); the cache is never
// reachable from scripts.
int params_first_read(lua_State* L) {
    State* s = state_of(L);
    lua_settop(L, 2);  // [1] cache, [2] key
    lua_pushvalue(L, 2);
    if (lua_rawget(L, lua_upvalueindex(3)) != LUA_TNUMBER) {
        lua_pushnil(L);  // not a parameter of the scene
        return 1;
    }
    s->params_read[size_t(lua_tointeger(L, -1))] = true;
    lua_pushvalue(L, 2);
    lua_rawget(L, lua_upvalueindex(2));
    lua_pushvalue(L, 2);
    lua_pushvalue(L, -2);
    lua_rawset(L, 1);
    return 1;
}

int params_newindex(lua_State* L) { return raise_script_error(L, "the params library is read-only"); }

// pairs(params) hands every value to the script: all of them count as read.
int params_pairs(lua_State* L) {
    State* s = state_of(L);
    std::fill(s->params_read.begin(), s->params_read.end(), true);
    lua_pushcfunction(L, [](lua_State* S) -> int {
        lua_settop(S, 2);
        return lua_next(S, 1) ? 2 : (lua_pushnil(S), 1);
    });
    lua_pushvalue(L, lua_upvalueindex(2));
    lua_pushnil(L);
    return 3;
}

/// Pushes the read-only `params` proxy of `layer`, whose reads are recorded in `s`.
void push_params(lua_State* L, State& s, const ShaderLayer& layer) {
    s.params_read.assign(layer.params.size(), false);
    lua_newuserdatauv(L, 0, 0);  // the proxy the script sees
    const int proxy = lua_gettop(L);
    lua_createtable(L, 0, 4);  // its metatable
    const int meta = lua_gettop(L);
    lua_createtable(L, 0, int(layer.params.size()));  // name -> value
    const int values = lua_gettop(L);
    lua_createtable(L, 0, int(layer.params.size()));  // name -> position in layer.params
    const int positions = lua_gettop(L);
    for (size_t i = 0; i < layer.params.size(); ++i) {
        const ShaderParam& p = layer.params[i];
        if (const double* d = std::get_if<double>(&p.value)) lua_pushnumber(L, *d);
        else if (const bool* b = std::get_if<bool>(&p.value)) lua_pushboolean(L, *b);
        else lua_pushstring(L, std::get<std::string>(p.value).c_str());
        lua_setfield(L, values, p.name.c_str());
        lua_pushinteger(L, lua_Integer(i));
        lua_setfield(L, positions, p.name.c_str());
    }
    lua_createtable(L, 0, int(layer.params.size()));  // the cache of values read
    lua_createtable(L, 0, 1);
    lua_pushlightuserdata(L, &s);
    lua_pushvalue(L, values);
    lua_pushvalue(L, positions);
    lua_pushcclosure(L, params_first_read, 3);
    lua_setfield(L, -2, "__index");
    lua_setmetatable(L, -2);
    lua_setfield(L, meta, "__index");
    lua_pushcfunction(L, params_newindex);
    lua_setfield(L, meta, "__newindex");
    lua_pushlightuserdata(L, &s);
    lua_pushvalue(L, values);
    lua_pushcclosure(L, params_pairs, 2);
    lua_setfield(L, meta, "__pairs");
    lua_pushboolean(L, 0);
    lua_setfield(L, meta, "__metatable");
    lua_settop(L, meta);
    lua_setmetatable(L, proxy);
}

// The position of `name` in `names`, appended when new (a cluster uses a few names).
uint32_t name_position(std::vector<std::string>* names, const std::string& name) {
    for (size_t i = 0; i < names->size(); ++i)
        if ((*names)[i] == name) return uint32_t(i);
    names->push_back(name);
    return uint32_t(names->size() - 1);
}

glm::vec3 to_glm(const lua::Vec3& v) { return {float(v.x), float(v.y), float(v.z)}; }

// Restores the stack to the error handler alone, however shade_cluster leaves.
struct StackReset {
    lua_State* L;
    ~StackReset() { lua_settop(L, 1); }
};

}  // namespace

ShaderRuntime::ShaderRuntime(const ShaderLayer& layer) : m_layer(layer), m_state(std::make_unique<State>(layer)) {
    MSTAMP_CHECK(layer.tracks && layer.brushes);
    State& s = *m_state;
    s.brushes = layer.brushes;
    s.fps = layer.tracks->fps;
    s.slot.brushes = layer.brushes;
    s.slot.fps = layer.tracks->fps;
    LuaSandbox& sb = s.sandbox;
    lua_State* L = sb.state();
    lua::register_math(sb);
    lua::register_cluster(sb);
    lua::register_stamp(sb);
    const std::pair<const char*, lua_CFunction> api[] = {
        {"brush_radius", l_brush_radius}, {"clip_seconds", l_clip_seconds}, {"clip_frames", l_clip_frames}};
    for (const auto& [name, fn] : api) {
        lua_pushlightuserdata(L, &s);
        lua_pushcclosure(L, fn, 1);
        sb.set_library_value(name);
    }
    lua_pushnumber(L, s.fps);  // frames per second of the scene, as a global
    sb.set_library_value("fps");
    push_params(L, s, layer);  // the scene's shader parameters, read-only
    sb.set_library_value("params");
    const std::string context = "layer " + layer.name;
    LuaFailure failure;
    if (!sb.compile(layer.shader.path, layer.shader.text, &failure)) throw to_error(failure, context);
    s.chunk_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    // The stamp is made once and retargets its slot for every cluster.
    lua::push_stamp(L, &s.slot);
    s.stamp_ref = luaL_ref(L, LUA_REGISTRYINDEX);

    // Run the chunk once now, so top-level errors and a missing shade() are reported at
    // once and the same way for any thread count.
    StackReset reset{L};
    lua_rawgeti(L, LUA_REGISTRYINDEX, s.chunk_ref);
    sb.push_environment();
    lua_pushvalue(L, -1);
    sb.set_chunk_environment(-3);
    lua_pushvalue(L, -2);
    if (!sb.call(0, 0, &failure)) throw to_error(failure, context);
    lua_getfield(L, -1, "shade");
    if (!lua_isfunction(L, -1))
        throw Error(layer.shader.path, "the shader defines no function shade(cluster, stamp) (" + context + ")");
    lua_Debug ar;
    lua_getinfo(L, ">S", &ar);
    s.shade_line = ar.linedefined;
}

ShaderRuntime::~ShaderRuntime() = default;

const std::vector<bool>& ShaderRuntime::params_read() const { return m_state->params_read; }

void ShaderRuntime::shade_cluster(size_t cluster_index, int stamp_id, const LayerNames& names, StampArena* arena,
                                  ClusterStamps* out) {
    out->stamps = {};
    out->params.clear();
    out->morphs.clear();
    out->param_names.clear();
    out->morph_names.clear();
    State& s = *m_state;
    LuaSandbox& sb = s.sandbox;
    lua_State* L = sb.state();
    const core::Tracks& tracks = *m_layer.tracks;
    const core::ClusterTrack& track = tracks.clusters[cluster_index];
    if (track.samples.empty() || int(track.samples.size()) != track.death - track.birth + 1)
        throw Error("tracks", "cluster " + std::to_string(track.id) + " has " + std::to_string(track.samples.size()) +
                                  " samples for its life " + std::to_string(track.birth) + ".." +
                                  std::to_string(track.death) + " (layer " + m_layer.name + ")");
    StackReset reset{L};
    LuaFailure failure;
    auto fail = [&](const std::string& where_frame) -> Error {
        return to_error(failure, "layer " + m_layer.name + ", cluster " + std::to_string(track.id) + where_frame);
    };

    // [1] handler, [2] environment, [3] shade, [4] cluster view, [5] stamp.
    lua_rawgeti(L, LUA_REGISTRYINDEX, s.chunk_ref);
    sb.push_environment();
    lua_pushvalue(L, -1);
    sb.set_chunk_environment(2);
    lua_pushvalue(L, 2);
    lua_remove(L, 2);
    if (!sb.call(0, 0, &failure)) throw fail("");
    lua_getfield(L, 2, "shade");
    if (!lua_isfunction(L, 3))
        throw Error(m_layer.shader.path, "shade is not a function (layer " + m_layer.name + ")");
    lua::push_cluster(L, s.index, track, track.birth);
    lua_rawgeti(L, LUA_REGISTRYINDEX, s.stamp_ref);

    // head and tail: nil, a number of frames, or a function of the cluster giving one.
    int extent[2] = {0, 0};
    const char* settings[2] = {"head", "tail"};
    for (int i = 0; i < 2; ++i) {
        lua_getfield(L, 2, settings[i]);
        if (lua_isfunction(L, -1)) {
            lua::retarget_cluster(L, 4, track, i == 0 ? track.birth : track.death);
            lua_pushvalue(L, 4);
            if (!sb.call(1, 1, &failure)) throw fail("");
        }
        if (!lua_isnil(L, -1)) {
            int ok = 0;
            const double v = lua_type(L, -1) == LUA_TNUMBER ? lua_tonumberx(L, -1, &ok) : 0.0;
            if (!ok || !std::isfinite(v) || v < 0.0 || v > 1e7)
                throw Error(m_layer.shader.path, std::string(settings[i]) + " must be a number of frames >= 0 (or a function of "
                            "the cluster returning one), got " + (ok ? std::to_string(v) : lua::type_name(L, -1)) +
                            " (layer " + m_layer.name + ", cluster " + std::to_string(track.id) + ")");
            extent[i] = int(std::ceil(v));
        }
        lua_pop(L, 1);
    }

    int first = track.birth - extent[0], last = track.death + extent[1];
    if (tracks.last_frame >= tracks.first_frame) {
        first = std::max(first, tracks.first_frame);
        last = std::min(last, tracks.last_frame);
    }
    StampRecord* records = arena->reserve(last >= first ? size_t(last - first + 1) : 0);
    size_t used = 0;
    lua::begin_stamp(L, &s.slot, track);
    // This frame's params and morph weights (reused: their keys keep their buffers).
    std::vector<std::pair<std::string, double>>& params = s.frame_params;
    std::vector<std::pair<std::string, double>>& morphs = s.frame_morphs;
    std::string message;
    for (int frame = first; frame <= last; ++frame) {
        lua::begin_frame(L, &s.slot, frame);
        lua::retarget_cluster(L, 4, track, frame);
        lua_pushvalue(L, 3);
        lua_pushvalue(L, 4);
        lua_pushvalue(L, 5);
        ++m_calls;
        if (!sb.call(2, 0, &failure)) throw fail(", frame " + std::to_string(frame));
        const lua::StampDraft& d = s.slot.draft;
        if (d.visible) {
            if (!d.brush) {
                failure = {m_layer.shader.path + ":" + std::to_string(s.shade_line),
                           "shade() left stamp.brush unset (set stamp.visible = false to skip a frame)"};
                throw fail(", frame " + std::to_string(frame));
            }
            if (!lua::collect_params(L, &s.slot, &params, &message) ||
                !lua::collect_morph(L, &s.slot, &morphs, &message)) {
                failure = {m_layer.shader.path + ":" + std::to_string(s.shade_line), message};
                throw fail(", frame " + std::to_string(frame));
            }
            StampInstance inst;
            inst.id = stamp_id;
            inst.cluster = track.id;
            inst.layer = names.layer;
            inst.brush = names.brushes.at(d.brush);
            inst.clip = d.clip ? names.clips.at(d.clip) : 0;
            inst.clip_time = d.clip_time;
            if (d.blend_clip) {
                inst.blend_clip = names.clips.at(d.blend_clip);
                inst.blend_clip_time = d.blend_clip_time;
                inst.blend_weight = float(d.blend_weight);
            }
            inst.position = to_glm(d.position);
            inst.orientation = glm::quat(float(d.orientation.w), float(d.orientation.x), float(d.orientation.y),
                                         float(d.orientation.z));
            inst.scale = to_glm(d.scale);
            inst.opacity = float(d.opacity);
            inst.tint = to_glm(d.tint);
            inst.params_begin = uint32_t(out->params.size());
            inst.params_count = uint32_t(params.size());
            if (out->params.empty() && !params.empty())
                out->params.reserve(size_t(last - frame + 1) * params.size());
            for (const auto& [key, value] : params) out->params.emplace_back(name_position(&out->param_names, key), value);
            inst.morph_begin = uint32_t(out->morphs.size());
            inst.morph_count = uint32_t(morphs.size());
            for (const auto& [key, value] : morphs) out->morphs.emplace_back(name_position(&out->morph_names, key), value);
            new (records + used++) StampRecord(frame, inst);
        }
        lua::end_frame(&s.slot);
    }
    lua::end_stamp(L, &s.slot);
    arena->commit(used);
    out->stamps = {records, used};
}

StampArena::~StampArena() {
    // Records are plain data (trivially destructible): the memory alone is released.
    static_assert(std::is_trivially_destructible_v<StampRecord>);
    for (Chunk& c : m_chunks) std::free(c.memory);
}

StampRecord* StampArena::reserve(size_t n) {
    if (m_chunks.empty() || m_chunks.back().capacity - m_chunks.back().used < n) {
        constexpr size_t kHuge = size_t(2) << 20;
        const size_t bytes = std::max(size_t(8) << 20, (n * sizeof(StampRecord) + kHuge - 1) / kHuge * kHuge);
        void* memory = std::aligned_alloc(kHuge, bytes);
        if (!memory) throw std::bad_alloc();
        madvise(memory, bytes, MADV_HUGEPAGE);  // advice only: plain pages when refused
        m_chunks.push_back({memory, bytes / sizeof(StampRecord), 0});
    }
    Chunk& c = m_chunks.back();
    return static_cast<StampRecord*>(c.memory) + c.used;
}

void StampArena::commit(size_t used) { m_chunks.back().used += used; }

}  // namespace mstamp::stamps
