// Internal to stamps/lua_*.cpp: the stamp a shader writes, one per cluster per layer.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/tracks.h"
#include "stamps/brush_catalog.h"
#include "stamps/lua_math.h"

struct lua_State;

namespace mstamp::stamps {

class LuaSandbox;

namespace lua {

/// The stamp's fields for the frame being shaded.
struct StampDraft {
    const BrushInfo* brush = nullptr;
    const ClipInfo* clip = nullptr;
    double clip_time = 0.0;
    Vec3 position;
    Quat orientation;
    Vec3 scale{1, 1, 1};
    double opacity = 1.0;
    Vec3 tint{1, 1, 1};
    bool visible = true;
    const ClipInfo* blend_clip = nullptr;  ///< blending from this clip (held at blend_clip_time)
    double blend_clip_time = 0.0;
    double blend_weight = 1.0;             ///< the weight of `clip`
};

/// The C++ side of the stamp userdata: the draft, the previous frame's transform (for
/// hold()), and what play() needs to turn a frame into a clip time.
struct StampSlot {
    const BrushCatalog* brushes = nullptr;
    double fps = 24.0;
    const core::ClusterTrack* track = nullptr;
    int frame = 0;
    StampDraft draft;
    Quat brush_basis_inverse;  ///< undoes the brush's own axes (cached per brush)
    const BrushInfo* basis_brush = nullptr;
    const char* last_brush_name = nullptr;  ///< the last name assigned to stamp.brush
    const BrushInfo* last_brush = nullptr;
    bool has_previous = false;
    Vec3 previous_position;
    Quat previous_orientation;
    Vec3 previous_scale{1, 1, 1};
    int state_ref = -2;   ///< registry ref of the per-stamp state table (LUA_NOREF when none)
    int params_ref = -2;  ///< registry ref of this frame's params table (LUA_NOREF when none)
    int morph_ref = -2;   ///< registry ref of this frame's morph table (LUA_NOREF when none)
    // What the previous frame showed, for play()'s blend, and the blend under way.
    const BrushInfo* previous_brush = nullptr;
    const ClipInfo* previous_clip = nullptr;
    double previous_clip_time = 0.0;
    const ClipInfo* previous_blend_clip = nullptr;
    double previous_blend_clip_time = 0.0;
    double previous_blend_weight = 1.0;
    const ClipInfo* blend_from = nullptr;  ///< the clip blended from, nullptr when not blending
    double blend_from_time = 0.0;
    int blend_start_frame = 0;
};

/// Pushes "a, b, c": the catalog's brush names, for messages. No C++ object outlives the
/// call, so a Lua error raised right after cannot leak one.
void push_brush_names(lua_State* L, const BrushCatalog& brushes);

/// Registers the stamp metatable.
void register_stamp(LuaSandbox& sandbox);

/// Pushes the stamp userdata that reads and writes `slot` (which must outlive it).
void push_stamp(lua_State* L, StampSlot* slot);

/// Starts a new stamp for `track`: a fresh state table, no previous transform.
void begin_stamp(lua_State* L, StampSlot* slot, const core::ClusterTrack& track);
/// Resets the draft for `frame`: at the cluster centre, identity orientation, unit scale,
/// opaque, white, visible, no brush, no clip, no params.
void begin_frame(lua_State* L, StampSlot* slot, int frame);
/// Reads this frame's params table into `params` (sorted by name); false with `error`
/// set when a key is not a string or a value not a finite number.
bool collect_params(lua_State* L, StampSlot* slot, std::vector<std::pair<std::string, double>>* params,
                    std::string* error);
/// Reads this frame's morph table into `morph` (sorted; index keys as "#INDEX"); false with
/// `error` set for a bad key or value, or more than kMaxMorphOverrides targets.
bool collect_morph(lua_State* L, StampSlot* slot, std::vector<std::pair<std::string, double>>* morph,
                   std::string* error);
/// Keeps the draft's transform for the next frame's hold().
void end_frame(StampSlot* slot);
/// Releases the state table.
void end_stamp(lua_State* L, StampSlot* slot);

}  // namespace lua
}  // namespace mstamp::stamps
