// A sandboxed Lua 5.4 state for user scripts (motion shaders, selection scores): safe
// libraries only, an instruction budget per call and a memory cap per state.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "core/error.h"

struct lua_State;

namespace mstamp::stamps {

/// Per-state limits. The budget counts Lua VM instructions of one call (C library work is
/// bounded by the memory cap instead).
struct SandboxLimits {
    int64_t instruction_budget = 5'000'000;
    size_t memory_limit_bytes = size_t(128) << 20;
};

/// A failed Lua call or compile: "file.lua:LINE" (or just the file when Lua gave no line) and
/// the message without its location.
struct LuaFailure {
    std::string location;
    std::string message;
};

/// The error "file.lua:LINE: message (context)"; `context` is e.g. "layer fish, cluster 3, frame 7".
Error to_error(const LuaFailure& failure, const std::string& context);

/// One Lua state for one worker thread. Scripts see only: assert error getmetatable ipairs
/// next pairs pcall rawequal rawget rawlen rawset select setmetatable tonumber tostring type,
/// and read-only math (without random/randomseed, which would break determinism), string
/// (without dump), table and utf8. There is no io, os, require, load, loadstring, dofile,
/// debug, package, collectgarbage or coroutine; setmetatable refuses __gc and __mode (their
/// effects follow garbage-collection timing). Stack slot 1 holds the error handler: users
/// of `state()` must leave it there.
class LuaSandbox {
public:
    explicit LuaSandbox(SandboxLimits limits = {});
    ~LuaSandbox();
    LuaSandbox(const LuaSandbox&) = delete;
    LuaSandbox& operator=(const LuaSandbox&) = delete;

    lua_State* state() const { return m_state; }
    const SandboxLimits& limits() const { return m_limits; }
    size_t memory_used() const;

    /// Pops the value on top of the stack into the library every environment reads from
    /// (for an API's functions and constants). Call before scripts run.
    void set_library_value(const char* name);
    /// Like set_library_value for a table, which scripts may read but never change.
    void set_readonly_library_table(const char* name);

    /// Compiles `source`, reported as `display_path` in messages, and pushes the chunk; on a
    /// syntax error pushes nothing and fills `failure`.
    bool compile(const std::string& display_path, const std::string& source, LuaFailure* failure);

    /// Pushes a new global environment: it starts with the library's values (copied in, so
    /// reads need no fallback) and its reads fall back to the library (for a name assigned
    /// nil); writes stay in this table, so scripts cannot change each other's globals.
    void push_environment();

    /// Makes the environment on top of the stack the globals of the chunk at `chunk_index`
    /// (pops the environment).
    void set_chunk_environment(int chunk_index);

    /// Calls the function below its `nargs` arguments on top of the stack under the
    /// instruction budget and memory cap; on success leaves `nresults` results, on failure
    /// leaves nothing and fills `failure` with the script's file and line.
    bool call(int nargs, int nresults, LuaFailure* failure);

    /// Values the runtime fetches on nearly every call (the vec3 metatable, ...), by slot
    /// (0 .. kCachedSlots-1): kept in the registry under an integer reference that the
    /// state's extra space leads to, which is cheaper to read than a registry key.
    static constexpr int kCachedSlots = 8;
    /// Pops the value on top of the stack into `slot`.
    static void set_cached(lua_State* L, int slot);
    /// Pushes the value of `slot`.
    static void push_cached(lua_State* L, int slot);

    struct Impl;  ///< allocator and hook bookkeeping, shared with the C callbacks

private:
    LuaFailure failure_from_message(const char* message) const;

    SandboxLimits m_limits;
    std::unique_ptr<Impl> m_impl;
    lua_State* m_state = nullptr;
    std::string m_display_path;  ///< the last compiled script, as messages name it
    std::string m_chunk_name;    ///< its file name, as Lua names it
    int m_library_ref = 0;
    int m_env_meta_ref = 0;
    int m_library_size = 0;  ///< entries of the library, counted at the first environment
};

/// Raises a Lua error located at the innermost Lua function on the stack (not at the C
/// function that raises it); use from C API functions and metamethods. Never returns.
int raise_script_error(lua_State* L, const char* format, ...);

}  // namespace mstamp::stamps
