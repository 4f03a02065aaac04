// The Lua sandbox: a capped allocator, a count hook for the instruction budget, safe
// libraries behind read-only proxies, and errors carried back as file:line + message.
#include "stamps/lua_sandbox.h"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <lua.hpp>
#include <tbb/scalable_allocator.h>

namespace mstamp::stamps {

struct LuaSandbox::Impl {
    size_t used = 0;
    size_t limit = 0;
    int64_t budget = 0;
    lua_State* state = nullptr;
    bool in_call = false;
    bool memory_refused = false;
    // Where the script was when an allocation was refused (no Lua message carries it).
    char refused_source[LUA_IDSIZE] = {0};
    int refused_line = 0;
    int cached[LuaSandbox::kCachedSlots] = {LUA_NOREF, LUA_NOREF, LUA_NOREF, LUA_NOREF,
                                            LUA_NOREF, LUA_NOREF, LUA_NOREF, LUA_NOREF};
};

namespace {

LuaSandbox::Impl* impl_of(lua_State* L) { return *static_cast<LuaSandbox::Impl**>(lua_getextraspace(L)); }

// Finds the innermost Lua function with a current line, from `level` outwards.
bool innermost_lua_location(lua_State* L, int level, lua_Debug* ar) {
    for (int l = level; l < 64 && lua_getstack(L, l, ar); ++l) {
        if (lua_getinfo(L, "Sl", ar) && ar->currentline > 0) return true;
    }
    return false;
}

void* capped_alloc(void* ud, void* ptr, size_t osize, size_t nsize) {
    auto* impl = static_cast<LuaSandbox::Impl*>(ud);
    if (nsize == 0) {
        if (ptr) impl->used -= osize;
        scalable_free(ptr);
        return nullptr;
    }
    const size_t old = ptr ? osize : 0;
    // Refuse only inside a protected call: a refusal elsewhere (the runtime pushing a value
    // between calls) would be an unprotected error. Those few small allocations may pass
    // the cap; the next script call then fails at its first allocation.
    if (nsize > old && impl->used + (nsize - old) > impl->limit && impl->in_call) {
        if (impl->state) {
            // Reading the call stack allocates nothing (lua_getinfo "Sl"), and Lua 5.4.4 keeps
            // its stack valid while it asks for memory, so the location can be taken here.
            lua_Debug ar;
            if (innermost_lua_location(impl->state, 0, &ar)) {
                std::snprintf(impl->refused_source, sizeof impl->refused_source, "%s", ar.short_src);
                impl->refused_line = ar.currentline;
            }
        }
        impl->memory_refused = true;
        return nullptr;
    }
    // TBB's allocator: thread-local pools suit one Lua state per worker thread.
    void* p = scalable_realloc(ptr, nsize);
    if (!p) return nullptr;
    impl->used = impl->used - old + nsize;
    return p;
}

void budget_hook(lua_State* L, lua_Debug* ar) {
    const LuaSandbox::Impl* impl = impl_of(L);
    // From now on fire at every instruction, so a script's own pcall cannot swallow the
    // error and keep looping.
    lua_sethook(L, budget_hook, LUA_MASKCOUNT, 1);
    lua_getinfo(L, "Sl", ar);
    if (ar->currentline > 0)
        lua_pushfstring(L, "%s:%d: instruction budget of %I exceeded (an endless loop?)", ar->short_src,
                        ar->currentline, lua_Integer(impl->budget));
    else
        lua_pushfstring(L, "instruction budget of %I exceeded (an endless loop?)", lua_Integer(impl->budget));
    lua_error(L);
}

bool has_location(const char* msg) {
    // "source:LINE: ..." as luaL_where writes it.
    const char* colon = std::strchr(msg, ':');
    while (colon) {
        const char* p = colon + 1;
        if (*p >= '0' && *p <= '9') {
            while (*p >= '0' && *p <= '9') ++p;
            if (*p == ':') return true;
        }
        colon = std::strchr(colon + 1, ':');
        if (colon && colon - msg > LUA_IDSIZE + 2) return false;
    }
    return false;
}

// pcall message handler: turns any error value into "source:LINE: message".
int message_handler(lua_State* L) {
    const char* msg = lua_tostring(L, 1);
    if (!msg) {
        if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING)
            msg = lua_tostring(L, -1);
        else
            msg = lua_pushfstring(L, "error object is a %s value", luaL_typename(L, 1));
    }
    lua_Debug ar;
    if (!has_location(msg) && innermost_lua_location(L, 1, &ar))
        lua_pushfstring(L, "%s:%d: %s", ar.short_src, ar.currentline, msg);
    else
        lua_pushstring(L, msg);
    return 1;
}

int readonly_newindex(lua_State* L) {
    return raise_script_error(L, "the %s library is read-only", lua_tostring(L, lua_upvalueindex(1)));
}

int proxy_pairs(lua_State* L) {
    // The iterator keeps the real table as its upvalue: pairs() hands the script the proxy as
    // its state, never the real table (which rawset could write into).
    lua_pushvalue(L, lua_upvalueindex(1));
    lua_pushcclosure(L, [](lua_State* S) -> int {
        lua_settop(S, 2);
        lua_pushvalue(S, lua_upvalueindex(1));
        lua_pushvalue(S, 2);
        return lua_next(S, 3) ? 2 : (lua_pushnil(S), 1);
    }, 1);
    lua_pushvalue(L, 1);
    lua_pushnil(L);
    return 3;
}

// Replaces the table on top of the stack with a read-only proxy of it named `name`. The proxy
// is a userdata, not a table: `rawset` cannot write into it, so no script can leave a value in
// a library that later clusters (run in the same Lua state) would see.
void make_readonly_proxy(lua_State* L, const char* name) {
    const int real = lua_gettop(L);
    lua_newuserdatauv(L, 0, 0);      // proxy
    lua_createtable(L, 0, 4);        // its metatable
    lua_pushvalue(L, real);
    lua_setfield(L, -2, "__index");
    lua_pushstring(L, name);
    lua_pushcclosure(L, readonly_newindex, 1);
    lua_setfield(L, -2, "__newindex");
    lua_pushvalue(L, real);
    lua_pushcclosure(L, proxy_pairs, 1);
    lua_setfield(L, -2, "__pairs");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_setmetatable(L, -2);
    lua_replace(L, real);
}

const char* const kSafeBase[] = {"assert", "error",  "getmetatable", "ipairs",   "next",     "pairs",
                                 "pcall",  "rawequal", "rawget",     "rawlen",   "rawset",   "select",
                                 "tonumber", "tostring", "type",     nullptr};

// setmetatable without finalizers or weak tables: both run or vanish with the collector's
// timing, which differs between threads, so results would depend on the thread count.
int guarded_setmetatable(lua_State* L) {
    if (lua_istable(L, 2)) {
        for (const char* field : {"__gc", "__mode"})
            if (lua_getfield(L, 2, field) != LUA_TNIL)
                return raise_script_error(L, "setmetatable: %s is not allowed in scripts (it would make results "
                                             "depend on garbage-collection timing)", field);
        lua_settop(L, 2);
    }
    lua_pushvalue(L, lua_upvalueindex(1));
    lua_insert(L, 1);
    lua_call(L, lua_gettop(L) - 1, 1);
    return 1;
}

}  // namespace

Error to_error(const LuaFailure& failure, const std::string& context) {
    return Error(failure.location, context.empty() ? failure.message : failure.message + " (" + context + ")");
}

int raise_script_error(lua_State* L, const char* format, ...) {
    lua_Debug ar;
    va_list args;
    va_start(args, format);
    if (innermost_lua_location(L, 1, &ar)) lua_pushfstring(L, "%s:%d: ", ar.short_src, ar.currentline);
    else lua_pushliteral(L, "");
    lua_pushvfstring(L, format, args);
    va_end(args);
    lua_concat(L, 2);
    return lua_error(L);
}

LuaSandbox::LuaSandbox(SandboxLimits limits) : m_limits(limits), m_impl(std::make_unique<Impl>()) {
    // The libraries themselves need some room; a cap below 1 MiB could not even open them.
    m_impl->limit = std::max<size_t>(limits.memory_limit_bytes, size_t(1) << 20);
    m_impl->budget = std::max<int64_t>(1, std::min<int64_t>(limits.instruction_budget, std::numeric_limits<int>::max()));
    m_state = lua_newstate(capped_alloc, m_impl.get());
    MSTAMP_CHECK(m_state != nullptr);
    m_impl->state = m_state;
    *static_cast<Impl**>(lua_getextraspace(m_state)) = m_impl.get();
    lua_State* L = m_state;
    lua_pushcfunction(L, message_handler);  // slot 1, for every call

    // Open the libraries into a scratch global table, then copy the safe parts out.
    luaL_requiref(L, LUA_GNAME, luaopen_base, 1);
    luaL_requiref(L, LUA_MATHLIBNAME, luaopen_math, 1);
    luaL_requiref(L, LUA_STRLIBNAME, luaopen_string, 1);
    luaL_requiref(L, LUA_TABLIBNAME, luaopen_table, 1);
    luaL_requiref(L, LUA_UTF8LIBNAME, luaopen_utf8, 1);
    lua_settop(L, 2);  // base table at 2

    lua_newtable(L);  // the library every environment reads (3)
    for (const char* const* name = kSafeBase; *name; ++name) {
        lua_getfield(L, 2, *name);
        lua_setfield(L, 3, *name);
    }
    lua_getfield(L, 2, "_VERSION");
    lua_setfield(L, 3, "_VERSION");
    lua_getfield(L, 2, "setmetatable");
    lua_pushcclosure(L, guarded_setmetatable, 1);
    lua_setfield(L, 3, "setmetatable");

    lua_getfield(L, 2, LUA_MATHLIBNAME);
    lua_pushnil(L);
    lua_setfield(L, -2, "random");
    lua_pushnil(L);
    lua_setfield(L, -2, "randomseed");
    make_readonly_proxy(L, LUA_MATHLIBNAME);
    lua_setfield(L, 3, LUA_MATHLIBNAME);

    lua_getfield(L, 2, LUA_STRLIBNAME);
    lua_pushnil(L);
    lua_setfield(L, -2, "dump");
    // Strings index the real string table through their metatable; hide that metatable.
    lua_pushliteral(L, "");
    lua_getmetatable(L, -1);
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_pop(L, 2);
    make_readonly_proxy(L, LUA_STRLIBNAME);
    lua_setfield(L, 3, LUA_STRLIBNAME);

    lua_getfield(L, 2, LUA_TABLIBNAME);
    make_readonly_proxy(L, LUA_TABLIBNAME);
    lua_setfield(L, 3, LUA_TABLIBNAME);
    lua_getfield(L, 2, LUA_UTF8LIBNAME);
    make_readonly_proxy(L, LUA_UTF8LIBNAME);
    lua_setfield(L, 3, LUA_UTF8LIBNAME);

    // The real globals are never reachable from scripts: empty them.
    lua_pushnil(L);
    while (lua_next(L, 2)) {
        lua_pop(L, 1);
        lua_pushvalue(L, -1);
        lua_pushnil(L);
        lua_rawset(L, 2);
    }
    lua_pushvalue(L, 3);
    m_library_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    lua_createtable(L, 0, 2);
    lua_pushvalue(L, 3);
    lua_setfield(L, -2, "__index");
    // Hidden from scripts: through getmetatable(_ENV).__index a script could write into
    // the library itself, for the clusters shaded after it in this state to see.
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    m_env_meta_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    // Unload the package machinery luaL_requiref registered.
    lua_pushnil(L);
    lua_setfield(L, LUA_REGISTRYINDEX, LUA_LOADED_TABLE);
    lua_settop(L, 1);
    // Shaders make many short-lived values (vec3s, option tables): the generational
    // collector handles those with less work than the incremental one. A minor collection
    // when memory has grown 100% since the last major one (Lua's default: 20%): a shader's
    // live data is small, so a fifth as many minor collections cost little memory, far
    // below the cap (which still binds: an allocation past it fails whatever the timing).
    lua_gc(L, LUA_GCGEN, 100, 0);
}

LuaSandbox::~LuaSandbox() {
    if (m_state) lua_close(m_state);
}

size_t LuaSandbox::memory_used() const { return m_impl->used; }

void LuaSandbox::set_cached(lua_State* L, int slot) {
    MSTAMP_CHECK(slot >= 0 && slot < kCachedSlots);
    Impl* impl = impl_of(L);
    if (impl->cached[slot] != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, impl->cached[slot]);
    impl->cached[slot] = luaL_ref(L, LUA_REGISTRYINDEX);
}

void LuaSandbox::push_cached(lua_State* L, int slot) { lua_rawgeti(L, LUA_REGISTRYINDEX, impl_of(L)->cached[slot]); }

void LuaSandbox::set_library_value(const char* name) {
    lua_rawgeti(m_state, LUA_REGISTRYINDEX, m_library_ref);
    lua_insert(m_state, -2);
    lua_setfield(m_state, -2, name);
    lua_pop(m_state, 1);
}

void LuaSandbox::set_readonly_library_table(const char* name) {
    make_readonly_proxy(m_state, name);
    set_library_value(name);
}

bool LuaSandbox::compile(const std::string& display_path, const std::string& source, LuaFailure* failure) {
    m_display_path = display_path;
    const size_t slash = display_path.find_last_of('/');
    m_chunk_name = slash == std::string::npos ? display_path : display_path.substr(slash + 1);
    const std::string chunk = "@" + m_chunk_name;
    // Text only: a precompiled binary chunk could break the VM's invariants.
    const int status = luaL_loadbufferx(m_state, source.data(), source.size(), chunk.c_str(), "t");
    if (status == LUA_OK) return true;
    if (failure) *failure = failure_from_message(lua_tostring(m_state, -1));
    lua_pop(m_state, 1);
    return false;
}

void LuaSandbox::push_environment() {
    lua_State* L = m_state;
    lua_rawgeti(L, LUA_REGISTRYINDEX, m_library_ref);
    if (m_library_size == 0) {
        lua_pushnil(L);
        while (lua_next(L, -2)) {
            ++m_library_size;
            lua_pop(L, 1);
        }
    }
    // The library's values are copied in, so that a script's global reads (clamp, vec3,
    // fps, ...) find them at once instead of missing here and falling back through the
    // metatable; the fallback stays, for a name the script assigned nil.
    lua_createtable(L, 0, m_library_size + 8);
    lua_pushnil(L);
    while (lua_next(L, -3)) {
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, -4);
    }
    lua_remove(L, -2);
    lua_rawgeti(L, LUA_REGISTRYINDEX, m_env_meta_ref);
    lua_setmetatable(L, -2);
}

void LuaSandbox::set_chunk_environment(int chunk_index) {
    const int index = lua_absindex(m_state, chunk_index);
    if (!lua_setupvalue(m_state, index, 1)) lua_pop(m_state, 1);
}

bool LuaSandbox::call(int nargs, int nresults, LuaFailure* failure) {
    lua_State* L = m_state;
    lua_sethook(L, budget_hook, LUA_MASKCOUNT, int(m_impl->budget));  // also resets the count
    m_impl->in_call = true;
    m_impl->memory_refused = false;
    m_impl->refused_line = 0;
    const int status = lua_pcall(L, nargs, nresults, 1);
    m_impl->in_call = false;
    if (status == LUA_OK) return true;
    if (failure) {
        if (status == LUA_ERRMEM) {
            char msg[160];
            std::snprintf(msg, sizeof msg, "memory limit of %zu MiB exceeded (unbounded allocation?)",
                          m_impl->limit >> 20);
            LuaFailure f{m_display_path, msg};
            if (m_impl->refused_line > 0 && m_chunk_name == m_impl->refused_source)
                f.location = m_display_path + ":" + std::to_string(m_impl->refused_line);
            *failure = f;
        } else {
            *failure = failure_from_message(lua_tostring(L, -1));
        }
    }
    lua_pop(L, 1);
    lua_gc(L, LUA_GCCOLLECT);
    return false;
}

LuaFailure LuaSandbox::failure_from_message(const char* message) const {
    const std::string msg = message ? message : "unknown Lua error";
    const std::string prefix = m_chunk_name + ":";
    if (msg.compare(0, prefix.size(), prefix) == 0) {
        size_t p = prefix.size();
        while (p < msg.size() && msg[p] >= '0' && msg[p] <= '9') ++p;
        if (p > prefix.size() && p < msg.size() && msg[p] == ':') {
            const std::string line = msg.substr(prefix.size(), p - prefix.size());
            size_t body = p + 1;
            if (body < msg.size() && msg[body] == ' ') ++body;
            return {m_display_path + ":" + line, msg.substr(body)};
        }
    }
    return {m_display_path, msg};
}

}  // namespace mstamp::stamps
