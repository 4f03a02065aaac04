// One motion shader compiled into one sandboxed Lua state: evaluates a cluster's frames in
// order and turns the stamp it writes into stamp instances.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <variant>
#include <vector>

#include "core/tracks.h"
#include "stamps/brush_catalog.h"
#include "stamps/lua_sandbox.h"
#include "stamps/stamp.h"

namespace mstamp::stamps {

/// A motion shader's text and the path messages name it by.
struct ShaderSource {
    std::string path;
    std::string text;
};

/// A shader parameter from the scene (`shader.params`), read in the script as `params.NAME`.
struct ShaderParam {
    std::string name;
    std::variant<double, bool, std::string> value;
};

/// What one layer's shader runs against. Every pointer must outlive the runtimes using it.
struct ShaderLayer {
    std::string name;                      ///< layer name, in stamps and in messages
    ShaderSource shader;
    const core::Tracks* tracks = nullptr;
    const BrushCatalog* brushes = nullptr;
    SandboxLimits limits;
    std::vector<ShaderParam> params{};     ///< the read-only global table `params`
    /// Every layer of the run (name, tracks), this one included, for
    /// `cluster:neighbours_in(layer, radius)`; empty: this layer alone (evaluate_stamps fills it).
    std::vector<std::pair<std::string, const core::Tracks*>> peers{};
};

/// Name ids of a layer, its brushes and their clips in the StampSet being built.
struct LayerNames {
    NameId layer = 0;
    std::unordered_map<const BrushInfo*, NameId> brushes;
    std::unordered_map<const ClipInfo*, NameId> clips;
};

/// A stamp with its frame, as a cluster's shading produces it.
using StampRecord = std::pair<int, StampInstance>;

/// Bump storage for stamp records in large chunks (on huge pages when the kernel allows):
/// a shot's records cost a few dozen page faults instead of tens of thousands. One per
/// worker thread; records stay valid until the arena is destroyed.
class StampArena {
public:
    StampArena() = default;
    ~StampArena();
    StampArena(const StampArena&) = delete;
    StampArena& operator=(const StampArena&) = delete;

    /// Room for up to `n` records, valid until the next call; `commit(used)` keeps the
    /// first `used` of them, the rest is reused by the next reserve.
    StampRecord* reserve(size_t n);
    void commit(size_t used);

private:
    struct Chunk {
        void* memory = nullptr;
        size_t capacity = 0;  ///< records
        size_t used = 0;
    };
    std::vector<Chunk> m_chunks;
};

/// One cluster's stamps in frame order (in a StampArena), before they are sorted into
/// frames. A stamp's params_begin/params_count index `params` here, its morph_begin/
/// morph_count `morphs`; each entry names its key by position in `param_names` (or
/// `morph_names`), which list the cluster's keys in order of first use.
struct ClusterStamps {
    std::span<const StampRecord> stamps;
    std::vector<std::pair<uint32_t, double>> params;
    std::vector<std::pair<uint32_t, double>> morphs;
    std::vector<std::string> param_names;
    std::vector<std::string> morph_names;
};

/// A layer's shader in one Lua state (one per worker thread). Not thread-safe; each cluster's
/// evaluation is a pure function of the shader, the tracks and the brushes: the chunk runs
/// afresh in a new global environment for every cluster, so nothing leaks between clusters.
class ShaderRuntime {
public:
    /// Compiles the shader; throws mstamp::Error "file.lua:LINE: message (layer L)" on a
    /// syntax error.
    explicit ShaderRuntime(const ShaderLayer& layer);
    ~ShaderRuntime();
    ShaderRuntime(const ShaderRuntime&) = delete;
    ShaderRuntime& operator=(const ShaderRuntime&) = delete;

    /// Evaluates cluster `cluster_index` of the tracks from `head` frames before its birth to
    /// `tail` frames after its death (within the tracks' frame range) into `out` (emptied
    /// first; its records go to `arena`), stamp id `stamp_id`, names from `names`. Throws
    /// mstamp::Error "file.lua:LINE: message (layer L, cluster C, frame F)" on any shader error.
    void shade_cluster(size_t cluster_index, int stamp_id, const LayerNames& names, StampArena* arena,
                       ClusterStamps* out);

    /// Shader calls made so far (one per cluster per evaluated frame).
    size_t call_count() const { return m_calls; }

    /// For each of the layer's params (in ShaderLayer::params order), whether the script has
    /// read it so far in this runtime: `params.NAME` or `params[NAME]` reads one, `pairs(params)`
    /// all of them.
    const std::vector<bool>& params_read() const;

    struct State;  ///< the Lua state and its bookkeeping (defined with the Lua code)

private:
    const ShaderLayer& m_layer;
    std::unique_ptr<State> m_state;
    size_t m_calls = 0;
};

}  // namespace mstamp::stamps
