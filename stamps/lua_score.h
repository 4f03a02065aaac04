// A per-point selection score from a sandboxed Lua script: `function score(p)` reads the
// point's features by name and returns a number; a threshold turns scores into a mask.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/features.h"
#include "stamps/lua_sandbox.h"
#include "stamps/lua_shader.h"

namespace mstamp::stamps {

/// A compiled score script, evaluated over feature tables in parallel (one Lua state per
/// worker thread, the script compiled once per state and kept across frames). A threshold turns
/// the scores into a selection through core::select_by_score. In the script,
/// `p["P.y"]`, `p.P.y`, `p.speed`, `p.age`... read the point's features, `p.frame` and
/// `p.time` the frame's; the math helpers of the motion shaders (vec3, clamp, smoothstep,
/// remap, noise, rand...) are available. Globals are read-only once the script has loaded,
/// so a score depends only on its point: results are identical for any thread count.
class LuaScore {
public:
    /// Compiles and loads the script; throws mstamp::Error "file.lua:LINE: message" on a
    /// syntax or top-level error, or when it defines no function score(p).
    explicit LuaScore(ShaderSource script, SandboxLimits limits = {});
    ~LuaScore();
    LuaScore(const LuaScore&) = delete;
    LuaScore& operator=(const LuaScore&) = delete;

    /// score(p) for every point of `table`, in point order. Throws mstamp::Error
    /// "file.lua:LINE: message (frame F, point N)" for the first failing point (the lowest
    /// index, whatever the thread count), e.g. for an unknown feature or a non-number result.
    std::vector<float> evaluate(const core::FeatureTable& table) const;

    struct Worker;

private:
    ShaderSource m_script;
    SandboxLimits m_limits;
    struct Workers;
    std::unique_ptr<Workers> m_workers;
    mutable std::atomic<uint64_t> m_generation{0};
};

}  // namespace mstamp::stamps
