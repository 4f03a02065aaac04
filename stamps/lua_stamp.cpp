// The stamp userdata: typed field writes (a wrong type is a script error at its line),
// play()/hold()/orient(), and the per-stamp state table.
#include "stamps/lua_stamp.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <lua.hpp>

#include "stamps/clip_playback.h"
#include "stamps/lua_sandbox.h"

namespace mstamp::stamps::lua {

namespace {

struct StampUd {
    uint32_t tag;
    StampSlot* slot;
};


enum Field {
    kBrush = 1, kClip, kClipTime, kPosition, kOrientation, kForward, kUp, kScale, kOpacity, kTint,
    kVisible, kParams, kState, kPlay, kHold, kOrient, kMorph
};

const std::pair<const char*, int> kFields[] = {
    {"brush", kBrush}, {"clip", kClip}, {"clip_time", kClipTime}, {"position", kPosition},
    {"orientation", kOrientation}, {"forward", kForward}, {"up", kUp}, {"scale", kScale},
    {"opacity", kOpacity}, {"tint", kTint}, {"visible", kVisible}, {"params", kParams},
    {"state", kState}, {"play", kPlay}, {"hold", kHold}, {"orient", kOrient}, {"morph", kMorph}};

// stamp:play's options.
enum Option { kLoop = 1, kOnce, kPingPong, kSpeed, kOffset, kStart, kBlend };
const std::pair<const char*, int> kOptions[] = {{"loop", kLoop},   {"once", kOnce},   {"pingpong", kPingPong},
                                                {"speed", kSpeed}, {"offset", kOffset}, {"start", kStart},
                                                {"blend", kBlend}};

StampSlot* slot_of(lua_State* L, int index) {
    if (tag_of(L, index) != uint32_t(Tag::Stamp))
        raise_script_error(L, "expected the stamp (call its methods with ':'), got %s", type_name(L, index));
    return static_cast<StampUd*>(lua_touserdata(L, index))->slot;
}

Vec3 to_vec(const glm::vec3& v) { return {double(v.x), double(v.y), double(v.z)}; }

Vec3 brush_forward(const StampSlot* s) { return s->draft.brush ? to_vec(s->draft.brush->forward) : Vec3{0, 0, 1}; }
Vec3 brush_up(const StampSlot* s) { return s->draft.brush ? to_vec(s->draft.brush->up) : Vec3{0, 1, 0}; }

// The rotation taking the brush's own axes to world forward/up.
Quat orientation_for(StampSlot* s, const Vec3& forward, const Vec3& up) {
    Quat world;
    quat_from_forward_up(forward, up, &world);
    if (s->basis_brush != s->draft.brush || !s->basis_brush) {
        Quat basis;
        quat_from_forward_up(brush_forward(s), brush_up(s), &basis);
        s->brush_basis_inverse = quat_inverse(basis);
        s->basis_brush = s->draft.brush;
    }
    return quat_multiply(world, s->brush_basis_inverse);
}

// Pushes "a, b, c" from `names` (a Lua buffer: nothing to leak when an error follows).
void push_joined(lua_State* L, const std::vector<std::string>& names) {
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (size_t i = 0; i < names.size(); ++i) {
        if (i) luaL_addstring(&b, ", ");
        luaL_addstring(&b, names[i].empty() ? "(unnamed)" : names[i].c_str());
    }
    if (names.empty()) luaL_addstring(&b, "none");
    luaL_pushresult(&b);
}

// Raises at the calling line unless `value` is a finite number.
double check_entry_number(lua_State* L, int value, const char* table, const char* key) {
    int ok = 0;
    const double v = lua_type(L, value) == LUA_TNUMBER ? lua_tonumberx(L, value, &ok) : 0.0;
    if (!ok) raise_script_error(L, "stamp.%s.%s must be a number, got %s", table, key, type_name(L, value));
    if (!std::isfinite(v)) raise_script_error(L, "stamp.%s.%s must be finite, got %f", table, key, v);
    return v;
}

// Checks one entry of stamp.params: a parameter name of the stamp's brush, a finite number.
void check_param_entry(lua_State* L, const StampSlot* s, int key, int value) {
    if (lua_type(L, key) != LUA_TSTRING)
        raise_script_error(L, "stamp.params keys must be strings, got %s", type_name(L, key));
    const char* name = lua_tostring(L, key);
    check_entry_number(L, value, "params", name);
    const BrushInfo* b = s->draft.brush;
    if (!b || !b->param_names) return;  // checked once the brush is set (or never: a bare catalog)
    for (const std::string& known : *b->param_names)
        if (known == name) return;
    push_joined(L, *b->param_names);
    raise_script_error(L, "brush '%s' has no parameter '%s' (it has: %s)", b->name.c_str(), name, lua_tostring(L, -1));
}

// Checks one entry of stamp.morph: a morph target of the brush by name, or by index from 0.
void check_morph_entry(lua_State* L, const StampSlot* s, int key, int value) {
    const BrushInfo* b = s->draft.brush;
    if (!b) raise_script_error(L, "stamp.morph: set stamp.brush first");
    if (lua_isinteger(L, key)) {
        const lua_Integer k = lua_tointeger(L, key);
        if (k < 0 || k >= lua_Integer(b->morph_targets.size()))
            raise_script_error(L, "brush '%s' has no morph target %d (it has %d)", b->name.c_str(), int(k),
                               int(b->morph_targets.size()));
        check_entry_number(L, value, "morph", lua_pushfstring(L, "[%d]", int(k)));
        lua_pop(L, 1);
        return;
    }
    if (lua_type(L, key) != LUA_TSTRING)
        raise_script_error(L, "stamp.morph keys must be target names or indices from 0, got %s", type_name(L, key));
    const char* name = lua_tostring(L, key);
    check_entry_number(L, value, "morph", name);
    for (const std::string& known : b->morph_targets)
        if (!known.empty() && known == name) return;
    push_joined(L, b->morph_targets);
    raise_script_error(L, "brush '%s' has no morph target '%s' (it has: %s)", b->name.c_str(), name, lua_tostring(L, -1));
}

// __newindex of the tables `stamp.params` and `stamp.morph` hand out: each new entry is
// checked at the line that writes it. Upvalues: the slot, and 0 (params) or 1 (morph).
int checked_newindex(lua_State* L) {
    const auto* s = static_cast<const StampSlot*>(lua_touserdata(L, lua_upvalueindex(1)));
    if (!lua_isnil(L, 3)) {
        if (lua_tointeger(L, lua_upvalueindex(2)) == 0) check_param_entry(L, s, 2, 3);
        else check_morph_entry(L, s, 2, 3);
    }
    lua_rawset(L, 1);
    return 0;
}

// Checks every entry of the table at `index` (an assignment to stamp.params or stamp.morph).
void check_table(lua_State* L, const StampSlot* s, int index, bool is_morph) {
    lua_pushnil(L);
    while (lua_next(L, index)) {
        if (is_morph) check_morph_entry(L, s, -2, -1);
        else check_param_entry(L, s, -2, -1);
        lua_pop(L, 1);
    }
}

// Pushes the table behind `*ref` (a new, checked one when there is none).
void push_checked_table(lua_State* L, StampSlot* s, int* ref, bool is_morph) {
    if (*ref != LUA_NOREF) {
        lua_rawgeti(L, LUA_REGISTRYINDEX, *ref);
        return;
    }
    lua_newtable(L);
    lua_createtable(L, 0, 1);
    lua_pushlightuserdata(L, s);
    lua_pushinteger(L, is_morph ? 1 : 0);
    lua_pushcclosure(L, checked_newindex, 2);
    lua_setfield(L, -2, "__newindex");
    lua_setmetatable(L, -2);
    lua_pushvalue(L, -1);
    *ref = luaL_ref(L, LUA_REGISTRYINDEX);
}

// The field named by the key at `key_index`, in __index and __newindex (whose upvalue 1 is
// the stamp's FieldTable), or 0.
int field_of(lua_State* L, int key_index) { return find_field(L, lua_upvalueindex(1), key_index); }

// Cross-fades from what the stamp showed on the previous frame when play() changes clip
// with `blend_seconds` > 0: the previous frame's clip (the one that dominated it, when it was
// itself blending) at its time then, held, weighted 1 − w; w rises linearly from 0 on the
// frame of the change to 1 `blend_seconds` later. A brush change, or no blend, is a cut.
void blend_into(StampSlot* s, double blend_seconds) {
    StampDraft& d = s->draft;
    const bool same_brush = s->has_previous && s->previous_brush == d.brush;
    if (!(blend_seconds > 0) || !same_brush || !s->previous_clip) {
        s->blend_from = nullptr;
        return;
    }
    if (s->previous_clip != d.clip) {
        const bool old_dominates = s->previous_blend_clip && s->previous_blend_weight < 0.5;
        s->blend_from = old_dominates ? s->previous_blend_clip : s->previous_clip;
        s->blend_from_time = old_dominates ? s->previous_blend_clip_time : s->previous_clip_time;
        s->blend_start_frame = s->frame;
    }
    if (!s->blend_from || s->blend_from == d.clip) {
        s->blend_from = nullptr;
        return;
    }
    const double w = double(s->frame - s->blend_start_frame) / s->fps / blend_seconds;
    if (w >= 1.0) {
        s->blend_from = nullptr;
        return;
    }
    d.blend_clip = s->blend_from;
    d.blend_clip_time = s->blend_from_time;
    d.blend_weight = std::max(0.0, w);
}

int stamp_play(lua_State* L) {
    StampSlot* s = slot_of(L, 1);
    const char* clip_name = lua_tostring(L, 2);
    if (lua_type(L, 2) != LUA_TSTRING)
        return raise_script_error(L, "stamp:play(clip, options): clip must be a string, got %s", type_name(L, 2));
    if (!s->draft.brush) return raise_script_error(L, "stamp:play(\"%s\"): set stamp.brush first", clip_name);
    const ClipInfo* clip = s->draft.brush->clip(clip_name);
    if (!clip) {
        luaL_Buffer b;
        luaL_buffinit(L, &b);
        for (size_t i = 0; i < s->draft.brush->clips.size(); ++i) {
            if (i) luaL_addstring(&b, ", ");
            luaL_addstring(&b, s->draft.brush->clips[i].name.c_str());
        }
        luaL_pushresult(&b);
        return raise_script_error(L, "unknown clip '%s' of brush '%s' (it has: %s)", clip_name,
                                  s->draft.brush->name.c_str(), lua_tostring(L, -1));
    }
    Playback playback;
    playback.start_frame = s->track->birth;
    double blend_seconds = 0.0;
    int modes = 0;
    if (!lua_isnoneornil(L, 3)) {
        if (!lua_istable(L, 3))
            return raise_script_error(L, "stamp:play: options must be a table, got %s", type_name(L, 3));
        lua_pushnil(L);
        while (lua_next(L, 3)) {
            if (lua_type(L, -2) != LUA_TSTRING) return raise_script_error(L, "stamp:play: option names must be strings");
            // Upvalue 1: the options' FieldTable.
            switch (Option(find_field(L, lua_upvalueindex(1), -2))) {
                case kLoop:
                case kOnce:
                case kPingPong: {
                    const Option mode = Option(find_field(L, lua_upvalueindex(1), -2));
                    if (!lua_isboolean(L, -1))
                        return raise_script_error(L, "stamp:play: option %s must be a boolean, got %s",
                                                  lua_tostring(L, -2), type_name(L, -1));
                    if (lua_toboolean(L, -1)) {
                        ++modes;
                        playback.mode = mode == kLoop ? PlayMode::Loop : mode == kOnce ? PlayMode::Once : PlayMode::PingPong;
                    }
                    break;
                }
                case kSpeed: playback.speed = check_finite_number(L, -1, "stamp:play option speed"); break;
                case kOffset: playback.offset_seconds = check_finite_number(L, -1, "stamp:play option offset"); break;
                case kStart: playback.start_frame = check_finite_number(L, -1, "stamp:play option start"); break;
                case kBlend:
                    blend_seconds = check_finite_number(L, -1, "stamp:play option blend");
                    if (blend_seconds < 0) return raise_script_error(L, "stamp:play: blend must be >= 0 seconds");
                    break;
                default:
                    return raise_script_error(
                        L, "stamp:play: unknown option '%s' (loop, once, pingpong, speed, offset, start, blend)",
                        lua_tostring(L, -2));
            }
            lua_pop(L, 1);
        }
    }
    if (modes > 1) return raise_script_error(L, "stamp:play: choose one of loop, once, pingpong");
    s->draft.clip = clip;
    s->draft.clip_time = clip_time_at(playback, s->frame, s->fps, clip->duration_seconds);
    blend_into(s, blend_seconds);
    return 0;
}

int stamp_hold(lua_State* L) {
    StampSlot* s = slot_of(L, 1);
    if (s->has_previous) {
        s->draft.position = s->previous_position;
        s->draft.orientation = s->previous_orientation;
        s->draft.scale = s->previous_scale;
    }
    return 0;
}

int stamp_orient(lua_State* L) {
    StampSlot* s = slot_of(L, 1);
    const Vec3 forward = check_vec3(L, 2, "stamp:orient forward");
    const Vec3 up = lua_isnoneornil(L, 3) ? Vec3{0, 1, 0} : check_vec3(L, 3, "stamp:orient up");
    if (forward.x == 0 && forward.y == 0 && forward.z == 0)
        return raise_script_error(L, "stamp:orient: forward is zero");
    s->draft.orientation = orientation_for(s, forward, up);
    return 0;
}

int stamp_index(lua_State* L) {
    StampSlot* s = static_cast<StampUd*>(lua_touserdata(L, 1))->slot;
    const StampDraft& d = s->draft;
    switch (Field(field_of(L, 2))) {
        case kBrush:
            if (d.brush) lua_pushstring(L, d.brush->name.c_str());
            else lua_pushnil(L);
            return 1;
        case kClip:
            if (d.clip) lua_pushstring(L, d.clip->name.c_str());
            else lua_pushnil(L);
            return 1;
        case kClipTime: lua_pushnumber(L, d.clip_time); return 1;
        case kPosition: push_vec3(L, d.position); return 1;
        case kOrientation: push_quat(L, d.orientation); return 1;
        case kForward: push_vec3(L, quat_rotate(d.orientation, brush_forward(s))); return 1;
        case kUp: push_vec3(L, quat_rotate(d.orientation, brush_up(s))); return 1;
        case kScale: push_vec3(L, d.scale); return 1;
        case kOpacity: lua_pushnumber(L, d.opacity); return 1;
        case kTint: push_vec3(L, d.tint); return 1;
        case kVisible: lua_pushboolean(L, d.visible); return 1;
        case kParams: push_checked_table(L, s, &s->params_ref, false); return 1;
        case kMorph: push_checked_table(L, s, &s->morph_ref, true); return 1;
        case kState: lua_rawgeti(L, LUA_REGISTRYINDEX, s->state_ref); return 1;
        case kPlay: lua_pushvalue(L, lua_upvalueindex(2)); return 1;  // stamp_play with its options
        case kHold: lua_pushcfunction(L, stamp_hold); return 1;
        case kOrient: lua_pushcfunction(L, stamp_orient); return 1;
    }
    const char* key = lua_tostring(L, 2);
    return raise_script_error(L, "stamp has no field '%s'", key ? key : type_name(L, 2));
}

int stamp_newindex(lua_State* L) {
    StampSlot* s = static_cast<StampUd*>(lua_touserdata(L, 1))->slot;
    StampDraft& d = s->draft;
    switch (Field(field_of(L, 2))) {
        case kBrush: {
            if (lua_type(L, 3) != LUA_TSTRING)
                return raise_script_error(L, "stamp.brush must be a string, got %s", type_name(L, 3));
            const char* name = lua_tostring(L, 3);
            // Shaders assign the same (interned) name string every frame; the last one is
            // kept alive in the stamp's user value, so an equal pointer is the same name.
            if (name == s->last_brush_name && s->last_brush) {
                if (s->last_brush != d.brush) d.clip = nullptr, d.clip_time = 0.0;
                d.brush = s->last_brush;
                return 0;
            }
            const BrushInfo* brush = s->brushes->find(name);
            if (!brush) {
                push_brush_names(L, *s->brushes);
                return raise_script_error(L, "unknown brush '%s' (the layer has: %s)", name, lua_tostring(L, -1));
            }
            if (brush != d.brush) d.clip = nullptr, d.clip_time = 0.0;
            d.brush = brush;
            lua_pushvalue(L, 3);
            lua_setiuservalue(L, 1, 1);
            s->last_brush_name = name;
            s->last_brush = brush;
            return 0;
        }
        case kPosition: d.position = check_vec3(L, 3, "stamp.position"); return 0;
        case kOrientation: d.orientation = check_quat(L, 3, "stamp.orientation"); return 0;
        case kForward: {
            const Vec3 f = check_vec3(L, 3, "stamp.forward");
            if (f.x == 0 && f.y == 0 && f.z == 0) return raise_script_error(L, "stamp.forward is zero");
            d.orientation = orientation_for(s, f, quat_rotate(d.orientation, brush_up(s)));
            return 0;
        }
        case kUp: {
            const Vec3 u = check_vec3(L, 3, "stamp.up");
            const double len = std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
            if (len == 0) return raise_script_error(L, "stamp.up is zero");
            const Vec3 un{u.x / len, u.y / len, u.z / len};
            // Keep up exact: make the current forward perpendicular to it.
            Vec3 f = quat_rotate(d.orientation, brush_forward(s));
            const double k = f.x * un.x + f.y * un.y + f.z * un.z;
            f = {f.x - un.x * k, f.y - un.y * k, f.z - un.z * k};
            if (f.x * f.x + f.y * f.y + f.z * f.z < 1e-12) f = std::fabs(un.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
            d.orientation = orientation_for(s, f, un);
            return 0;
        }
        case kScale:
            if (lua_type(L, 3) == LUA_TNUMBER) {
                const double k = check_finite_number(L, 3, "stamp.scale");
                d.scale = {k, k, k};
            } else if (to_vec3(L, 3)) {
                d.scale = check_vec3(L, 3, "stamp.scale");
            } else {
                return raise_script_error(L, "stamp.scale must be a number or a vec3, got %s", type_name(L, 3));
            }
            // What stamps.json accepts (stamps/stamps_io.h): a zero or negative scale has no
            // inverse for the renderer's normals.
            if (!(d.scale.x > 0 && d.scale.y > 0 && d.scale.z > 0))
                return raise_script_error(
                    L, "stamp.scale must be > 0 (set stamp.visible = false to hide a stamp)");
            return 0;
        case kOpacity:
            d.opacity = check_finite_number(L, 3, "stamp.opacity");
            if (!(d.opacity >= 0 && d.opacity <= 1))
                return raise_script_error(L, "stamp.opacity must be in [0, 1], got %f", d.opacity);
            return 0;
        case kTint:
            d.tint = check_vec3(L, 3, "stamp.tint");
            if (!(d.tint.x >= 0 && d.tint.y >= 0 && d.tint.z >= 0))
                return raise_script_error(L, "stamp.tint must be >= 0 in every channel");
            return 0;
        case kVisible:
            if (!lua_isboolean(L, 3))
                return raise_script_error(L, "stamp.visible must be a boolean, got %s", type_name(L, 3));
            d.visible = lua_toboolean(L, 3);
            return 0;
        case kParams:
        case kMorph: {
            const bool is_morph = field_of(L, 2) == kMorph;
            if (!lua_istable(L, 3))
                return raise_script_error(L, "stamp.%s must be a table, got %s", is_morph ? "morph" : "params",
                                          type_name(L, 3));
            check_table(L, s, 3, is_morph);
            int* ref = is_morph ? &s->morph_ref : &s->params_ref;
            if (*ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, *ref);
            lua_pushvalue(L, 3);
            *ref = luaL_ref(L, LUA_REGISTRYINDEX);
            return 0;
        }
        case kClip:
            return raise_script_error(L, "stamp.clip is set by stamp:play(clip, options)");
        case kClipTime: {
            const double t = check_finite_number(L, 3, "stamp.clip_time");
            if (!d.clip) return raise_script_error(L, "stamp.clip_time: play a clip first (stamp:play(clip))");
            d.clip_time = t;
            return 0;
        }
        case kState:
            return raise_script_error(L, "stamp.state cannot be replaced; set its fields instead");
        case kPlay:
        case kHold:
        case kOrient:
            return raise_script_error(L, "stamp methods cannot be replaced");
    }
    const char* key = lua_tostring(L, 2);
    return raise_script_error(L, "stamp has no field '%s' (brush, position, orientation, forward, up, scale, "
                                 "opacity, tint, visible, params, morph, clip_time, state)", key ? key : type_name(L, 2));
}

int stamp_tostring(lua_State* L) {
    const StampSlot* s = static_cast<StampUd*>(lua_touserdata(L, 1))->slot;
    lua_pushfstring(L, "stamp(cluster %d, frame %d)", s->track ? s->track->id : -1, s->frame);
    return 1;
}

}  // namespace

void push_brush_names(lua_State* L, const BrushCatalog& brushes) {
    std::string joined;
    for (const std::string& name : brushes.names()) joined += (joined.empty() ? "" : ", ") + name;
    lua_pushlstring(L, joined.data(), joined.size());
}

void register_stamp(LuaSandbox& sandbox) {
    lua_State* L = sandbox.state();
    lua_newtable(L);
    const luaL_Reg fns[] = {{"__index", stamp_index}, {"__newindex", stamp_newindex}, {nullptr, nullptr}};
    for (const luaL_Reg* r = fns; r->func; ++r) {
        push_field_table(L, kFields, std::size(kFields));
        push_field_table(L, kOptions, std::size(kOptions));
        lua_pushcclosure(L, stamp_play, 1);
        lua_pushcclosure(L, r->func, 2);
        lua_setfield(L, -2, r->name);
    }
    lua_pushcfunction(L, stamp_tostring);
    lua_setfield(L, -2, "__tostring");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    LuaSandbox::set_cached(L, kStampMetaSlot);
}

void push_stamp(lua_State* L, StampSlot* slot) {
    auto* ud = static_cast<StampUd*>(lua_newuserdatauv(L, sizeof(StampUd), 1));
    ud->tag = uint32_t(Tag::Stamp);
    ud->slot = slot;
    LuaSandbox::push_cached(L, kStampMetaSlot);
    lua_setmetatable(L, -2);
}

void begin_stamp(lua_State* L, StampSlot* slot, const core::ClusterTrack& track) {
    end_stamp(L, slot);
    slot->track = &track;
    slot->has_previous = false;
    slot->blend_from = nullptr;
    lua_newtable(L);
    slot->state_ref = luaL_ref(L, LUA_REGISTRYINDEX);
}

void begin_frame(lua_State* L, StampSlot* slot, int frame) {
    slot->frame = frame;
    StampDraft& d = slot->draft;
    d = StampDraft{};
    const glm::vec3& c = slot->track->at(frame).center;
    d.position = {double(c.x), double(c.y), double(c.z)};
    for (int* ref : {&slot->params_ref, &slot->morph_ref})
        if (*ref != LUA_NOREF) {
            luaL_unref(L, LUA_REGISTRYINDEX, *ref);
            *ref = LUA_NOREF;
        }
}

namespace {
// Reads the table behind `ref` into `out` (sorted by key), checking what an assignment after
// the checked writes may have slipped in; false with `error` set.
bool collect_table(lua_State* L, const StampSlot* slot, int ref, bool is_morph,
                   std::vector<std::pair<std::string, double>>* out, std::string* error) {
    if (ref == LUA_NOREF) {
        out->clear();
        return true;
    }
    const char* table = is_morph ? "stamp.morph" : "stamp.params";
    lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
    const int t = lua_gettop(L);
    // Entries are written over the vector's old ones, so their keys keep their buffers.
    size_t n = 0;
    lua_pushnil(L);
    while (lua_next(L, t)) {
        if (n == out->size()) out->emplace_back();
        std::string& key = (*out)[n].first;
        if (is_morph && lua_isinteger(L, -2)) {
            const lua_Integer k = lua_tointeger(L, -2);
            if (k < 0 || !slot->draft.brush || k >= lua_Integer(slot->draft.brush->morph_targets.size())) {
                *error = std::string(table) + ": no morph target " + std::to_string(k);
                lua_settop(L, t - 1);
                return false;
            }
            key = "#" + std::to_string(k);
        } else if (lua_type(L, -2) == LUA_TSTRING) {
            size_t len = 0;
            const char* k = lua_tolstring(L, -2, &len);
            key.assign(k, len);
        } else {
            *error = std::string(table) + " keys must be strings, got " + type_name(L, -2);
            lua_settop(L, t - 1);
            return false;
        }
        int ok = 0;
        const double v = lua_type(L, -1) == LUA_TNUMBER ? lua_tonumberx(L, -1, &ok) : 0.0;
        if (!ok || !std::isfinite(v)) {
            *error = std::string(table) + "." + key + " must be a finite number, got " +
                     (ok ? std::string("a non-finite number") : std::string(type_name(L, -1)));
            lua_settop(L, t - 1);
            return false;
        }
        const BrushInfo* b = slot->draft.brush;
        const std::vector<std::string>* known = nullptr;
        if (b && !is_morph && b->param_names) known = &*b->param_names;
        if (b && is_morph && key[0] != '#') known = &b->morph_targets;
        if (known && std::find(known->begin(), known->end(), key) == known->end()) {
            *error = "brush '" + b->name + "' has no " + (is_morph ? "morph target '" : "parameter '") + key + "'";
            lua_settop(L, t - 1);
            return false;
        }
        (*out)[n++].second = v;
        lua_pop(L, 1);
    }
    lua_settop(L, t - 1);
    out->resize(n);
    if (is_morph && out->size() > kMaxMorphOverrides) {
        *error = "stamp.morph sets " + std::to_string(out->size()) + " targets; a stamp takes at most " +
                 std::to_string(kMaxMorphOverrides);
        return false;
    }
    std::sort(out->begin(), out->end());
    return true;
}
}  // namespace

bool collect_params(lua_State* L, StampSlot* slot, std::vector<std::pair<std::string, double>>* params,
                    std::string* error) {
    return collect_table(L, slot, slot->params_ref, false, params, error);
}

bool collect_morph(lua_State* L, StampSlot* slot, std::vector<std::pair<std::string, double>>* morph,
                   std::string* error) {
    return collect_table(L, slot, slot->morph_ref, true, morph, error);
}

void end_frame(StampSlot* slot) {
    const StampDraft& d = slot->draft;
    if (!d.clip) slot->blend_from = nullptr;
    slot->previous_brush = d.brush;
    slot->previous_clip = d.clip;
    slot->previous_clip_time = d.clip_time;
    slot->previous_blend_clip = d.blend_clip;
    slot->previous_blend_clip_time = d.blend_clip_time;
    slot->previous_blend_weight = d.blend_weight;
    slot->has_previous = true;
    slot->previous_position = slot->draft.position;
    slot->previous_orientation = slot->draft.orientation;
    slot->previous_scale = slot->draft.scale;
}

void end_stamp(lua_State* L, StampSlot* slot) {
    if (slot->state_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, slot->state_ref);
    if (slot->params_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, slot->params_ref);
    if (slot->morph_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, slot->morph_ref);
    slot->state_ref = LUA_NOREF;
    slot->params_ref = LUA_NOREF;
    slot->morph_ref = LUA_NOREF;
}

}  // namespace mstamp::stamps::lua
