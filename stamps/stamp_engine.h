// The stamp engine: runs each layer's motion shader over all its clusters in parallel and
// gathers the stamps per frame.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "stamps/lua_shader.h"
#include "stamps/stamp.h"

namespace mstamp::stamps {

/// What one engine run did.
struct StampRunStats {
    size_t shader_calls = 0;  ///< shade() calls over all layers, clusters and frames
    /// Per layer (in the order given), the names of its params the shader never read while
    /// shading all of its clusters, in params order. Empty for a layer without clusters: its
    /// shade() never ran, so nothing can be said.
    std::vector<std::vector<std::string>> unread_params;
};

/// Evaluates every layer's shader over all of its clusters (in parallel across clusters,
/// each cluster's frames in order) and returns the stamps of every frame of the tracks'
/// range, ordered by layer, then cluster. Stamp ids number (layer, cluster) pairs from 0 in
/// that order. The result is identical for any thread count. Any shader error stops the
/// run: the mstamp::Error thrown is the one of the first failing cluster in layer/cluster
/// order, whatever the thread count. All layers must share one fps.
StampSet evaluate_stamps(const std::vector<ShaderLayer>& layers, StampRunStats* stats = nullptr);

}  // namespace mstamp::stamps
