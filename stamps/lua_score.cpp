// Per-point Lua scores: a point userdata reading FeatureTable columns in place, grouped
// names (p.P.y for column "P.y"), read-only globals, parallel evaluation over points.
#include "stamps/lua_score.h"

#include <cmath>
#include <limits>
#include <optional>

#include <lua.hpp>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "stamps/lua_math.h"

namespace mstamp::stamps {

namespace {

constexpr lua_Integer kFrameCode = 1 << 30;
constexpr lua_Integer kTimeCode = kFrameCode + 1;

}  // namespace

struct LuaScore::Worker {
    Worker(const ShaderSource& script, const SandboxLimits& limits);
    void bind(const core::FeatureTable& table, uint64_t generation);
    float score(size_t point, LuaFailure* failure, bool* ok);

    LuaSandbox sandbox;
    std::string path;
    int score_line = 0;  ///< where score() is defined, for errors about its result
    const core::FeatureTable* table = nullptr;
    uint64_t generation = 0;
    size_t point = 0;
    std::vector<std::string> group_prefixes;
    int score_ref = LUA_NOREF;
    int point_ref = LUA_NOREF;
    int keys_ref = LUA_NOREF;
    int groups_ref = LUA_NOREF;
};

namespace {

using Worker = LuaScore::Worker;

struct PointUd {
    uint32_t tag;
    Worker* worker;
};
struct GroupUd {
    uint32_t tag;
    Worker* worker;
    int group;
};

const char kPointMeta = 0;
const char kGroupMeta = 0;

int push_code(lua_State* L, Worker* w, lua_Integer code, const char* name) {
    if (code >= 1 && code <= lua_Integer(w->table->columns.size())) {
        const core::Attribute& column = w->table->columns[size_t(code - 1)];
        lua_pushnumber(L, w->point < column.values.size() ? double(column.values[w->point]) : 0.0);
        return 1;
    }
    if (code < 0) {
        lua_rawgeti(L, LUA_REGISTRYINDEX, w->groups_ref);
        lua_rawgeti(L, -1, -code);
        return 1;
    }
    if (code == kFrameCode) {
        lua_pushinteger(L, w->table->frame);
        return 1;
    }
    if (code == kTimeCode) {
        lua_pushnumber(L, w->table->time_seconds);
        return 1;
    }
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (size_t i = 0; i < w->table->columns.size(); ++i) {
        if (i) luaL_addstring(&b, ", ");
        luaL_addstring(&b, w->table->columns[i].name.c_str());
    }
    luaL_pushresult(&b);
    return raise_script_error(L, "unknown feature '%s' (the frame has: %s)", name, lua_tostring(L, -1));
}

lua_Integer code_of(lua_State* L, Worker* w, int key_index) {
    lua_rawgeti(L, LUA_REGISTRYINDEX, w->keys_ref);
    lua_pushvalue(L, key_index);
    const lua_Integer code = lua_rawget(L, -2) == LUA_TNUMBER ? lua_tointeger(L, -1) : 0;
    lua_pop(L, 2);
    return code;
}

int point_index(lua_State* L) {
    Worker* w = static_cast<PointUd*>(lua_touserdata(L, 1))->worker;
    const char* name = lua_tostring(L, 2);
    return push_code(L, w, code_of(L, w, 2), name ? name : lua::type_name(L, 2));
}

int group_index(lua_State* L) {
    const GroupUd* g = static_cast<GroupUd*>(lua_touserdata(L, 1));
    Worker* w = g->worker;
    const char* sub = lua_tostring(L, 2);
    if (!sub) return raise_script_error(L, "feature names are strings, got %s", lua::type_name(L, 2));
    const char* full = lua_pushfstring(L, "%s.%s", w->group_prefixes[size_t(g->group)].c_str(), sub);
    const lua_Integer code = code_of(L, w, lua_gettop(L));
    return push_code(L, w, code >= 1 && code < kFrameCode ? code : 0, full);
}

int readonly(lua_State* L) {
    return raise_script_error(L, "a score script cannot assign here: points, features and globals are read-only");
}

void make_meta(lua_State* L, const void* key, lua_CFunction index) {
    lua_newtable(L);
    lua_pushcfunction(L, index);
    lua_setfield(L, -2, "__index");
    lua_pushcfunction(L, readonly);
    lua_setfield(L, -2, "__newindex");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_rawsetp(L, LUA_REGISTRYINDEX, key);
}

}  // namespace

LuaScore::Worker::Worker(const ShaderSource& script, const SandboxLimits& limits)
    : sandbox(limits), path(script.path) {
    lua_State* L = sandbox.state();
    lua::register_math(sandbox);
    make_meta(L, &kPointMeta, point_index);
    make_meta(L, &kGroupMeta, group_index);
    LuaFailure failure;
    if (!sandbox.compile(script.path, script.text, &failure)) throw to_error(failure, "");
    sandbox.push_environment();
    lua_pushvalue(L, -1);
    sandbox.set_chunk_environment(-3);  // [chunk, env]
    lua_insert(L, -2);                  // [env, chunk]
    if (!sandbox.call(0, 0, &failure)) {
        lua_settop(L, 1);
        throw to_error(failure, "");
    }
    // Freeze the globals: move them behind a proxy whose writes are errors.
    const int env = lua_gettop(L);
    lua_newtable(L);
    const int backing = lua_gettop(L);
    lua_pushnil(L);
    while (lua_next(L, env)) {
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, backing);
    }
    lua_pushnil(L);
    while (lua_next(L, backing)) {
        lua_pop(L, 1);
        lua_pushvalue(L, -1);
        lua_pushnil(L);
        lua_rawset(L, env);
    }
    lua_getmetatable(L, env);
    lua_setmetatable(L, backing);
    lua_newtable(L);
    lua_pushvalue(L, backing);
    lua_setfield(L, -2, "__index");
    lua_pushcfunction(L, readonly);
    lua_setfield(L, -2, "__newindex");
    lua_setmetatable(L, env);
    lua_getfield(L, backing, "score");
    if (!lua_isfunction(L, -1)) {
        lua_settop(L, 1);
        throw Error(script.path, "the script defines no function score(p)");
    }
    lua_pushvalue(L, -1);
    lua_Debug ar;
    lua_getinfo(L, ">S", &ar);
    score_line = ar.linedefined;
    score_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    auto* p = static_cast<PointUd*>(lua_newuserdatauv(L, sizeof(PointUd), 0));
    p->tag = uint32_t(lua::Tag::Point);
    p->worker = this;
    lua_rawgetp(L, LUA_REGISTRYINDEX, &kPointMeta);
    lua_setmetatable(L, -2);
    point_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    lua_settop(L, 1);
}

void LuaScore::Worker::bind(const core::FeatureTable& features, uint64_t gen) {
    table = &features;
    if (generation == gen) return;
    generation = gen;
    lua_State* L = sandbox.state();
    if (keys_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, keys_ref);
    if (groups_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, groups_ref);
    group_prefixes.clear();
    lua_createtable(L, 0, int(features.columns.size()) + 4);  // keys
    lua_newtable(L);                                           // groups
    for (size_t i = 0; i < features.columns.size(); ++i) {
        lua_pushinteger(L, lua_Integer(i + 1));
        lua_setfield(L, -3, features.columns[i].name.c_str());
    }
    for (const core::Attribute& c : features.columns) {
        const size_t dot = c.name.find('.');
        if (dot == std::string::npos || dot == 0) continue;
        const std::string prefix = c.name.substr(0, dot);
        if (features.find(prefix)) continue;  // a column of that name wins
        bool known = false;
        for (const std::string& g : group_prefixes) known |= g == prefix;
        if (known) continue;
        group_prefixes.push_back(prefix);
        const int group = int(group_prefixes.size());
        auto* g = static_cast<GroupUd*>(lua_newuserdatauv(L, sizeof(GroupUd), 0));
        g->tag = uint32_t(lua::Tag::PointGroup);
        g->worker = this;
        g->group = group - 1;
        lua_rawgetp(L, LUA_REGISTRYINDEX, &kGroupMeta);
        lua_setmetatable(L, -2);
        lua_rawseti(L, -2, group);
        lua_pushinteger(L, -group);
        lua_setfield(L, -3, prefix.c_str());
    }
    if (!features.find("frame")) {
        lua_pushinteger(L, kFrameCode);
        lua_setfield(L, -3, "frame");
    }
    if (!features.find("time")) {
        lua_pushinteger(L, kTimeCode);
        lua_setfield(L, -3, "time");
    }
    groups_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    keys_ref = luaL_ref(L, LUA_REGISTRYINDEX);
}

float LuaScore::Worker::score(size_t index, LuaFailure* failure, bool* ok) {
    lua_State* L = sandbox.state();
    point = index;
    lua_rawgeti(L, LUA_REGISTRYINDEX, score_ref);
    lua_rawgeti(L, LUA_REGISTRYINDEX, point_ref);
    if (!sandbox.call(1, 1, failure)) {
        *ok = false;
        return 0.0f;
    }
    float value = 0.0f;
    if (lua_type(L, -1) == LUA_TNUMBER) {
        value = float(lua_tonumber(L, -1));
        *ok = std::isfinite(value);
        if (!*ok) failure->message = "score() returned a non-finite number";
    } else if (lua_isboolean(L, -1)) {
        value = lua_toboolean(L, -1) ? 1.0f : 0.0f;
        *ok = true;
    } else {
        *ok = false;
        failure->message = std::string("score() must return a number, got ") + lua::type_name(L, -1);
    }
    if (!*ok) failure->location = path + ":" + std::to_string(score_line);
    lua_settop(L, 1);
    return value;
}

struct LuaScore::Workers {
    tbb::enumerable_thread_specific<std::unique_ptr<Worker>> local;
};

LuaScore::LuaScore(ShaderSource script, SandboxLimits limits)
    : m_script(std::move(script)), m_limits(limits), m_workers(std::make_unique<Workers>()) {
    // Load once here so that script errors surface at construction, on this thread.
    m_workers->local.local() = std::make_unique<Worker>(m_script, m_limits);
}

LuaScore::~LuaScore() = default;

std::vector<float> LuaScore::evaluate(const core::FeatureTable& table) const {
    const uint64_t generation = ++m_generation;
    const size_t n = table.point_count;
    std::vector<float> out(n, 0.0f);
    constexpr size_t kNone = std::numeric_limits<size_t>::max();
    std::atomic<size_t> first_error{kNone};
    tbb::enumerable_thread_specific<std::optional<std::pair<size_t, Error>>> errors;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 512), [&](const tbb::blocked_range<size_t>& range) {
        if (range.begin() > first_error.load(std::memory_order_relaxed)) return;
        std::unique_ptr<Worker>& worker = m_workers->local.local();
        auto record = [&](size_t i, Error e) {
            auto& slot = errors.local();
            if (!slot || i < slot->first) slot.emplace(i, std::move(e));
            size_t cur = first_error.load();
            while (i < cur && !first_error.compare_exchange_weak(cur, i)) {
            }
        };
        try {
            if (!worker) worker = std::make_unique<Worker>(m_script, m_limits);
        } catch (const Error& e) {
            record(range.begin(), e);
            return;
        }
        worker->bind(table, generation);
        LuaFailure failure;
        for (size_t i = range.begin(); i != range.end(); ++i) {
            if (i > first_error.load(std::memory_order_relaxed)) return;
            bool ok = true;
            out[i] = worker->score(i, &failure, &ok);
            if (!ok) {
                record(i, to_error(failure, "frame " + std::to_string(table.frame) + ", point " + std::to_string(i)));
                return;
            }
        }
    });
    if (first_error.load() != kNone) {
        for (auto& e : errors)
            if (e && e->first == first_error.load()) throw e->second;
    }
    return out;
}

}  // namespace mstamp::stamps
