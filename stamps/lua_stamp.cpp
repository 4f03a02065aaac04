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

const char kStampMeta = 0;

enum Field {
    kBrush = 1, kClip, kClipTime, kPosition, kOrientation, kForward, kUp, kScale, kOpacity, kTint,
    kVisible, kParams, kState, kPlay, kHold, kOrient
};

const std::pair<const char*, Field> kFields[] = {
    {"brush", kBrush}, {"clip", kClip}, {"clip_time", kClipTime}, {"position", kPosition},
    {"orientation", kOrientation}, {"forward", kForward}, {"up", kUp}, {"scale", kScale},
    {"opacity", kOpacity}, {"tint", kTint}, {"visible", kVisible}, {"params", kParams},
    {"state", kState}, {"play", kPlay}, {"hold", kHold}, {"orient", kOrient}};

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

int field_of(lua_State* L, int key_index) {
    lua_pushvalue(L, key_index);
    const int field = lua_rawget(L, lua_upvalueindex(1)) == LUA_TNUMBER ? int(lua_tointeger(L, -1)) : 0;
    lua_pop(L, 1);
    return field;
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
    int modes = 0;
    if (!lua_isnoneornil(L, 3)) {
        if (!lua_istable(L, 3))
            return raise_script_error(L, "stamp:play: options must be a table, got %s", type_name(L, 3));
        lua_pushnil(L);
        while (lua_next(L, 3)) {
            const char* key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : nullptr;
            if (!key) return raise_script_error(L, "stamp:play: option names must be strings");
            if (!std::strcmp(key, "loop") || !std::strcmp(key, "once") || !std::strcmp(key, "pingpong")) {
                if (!lua_isboolean(L, -1))
                    return raise_script_error(L, "stamp:play: option %s must be a boolean, got %s", key,
                                              type_name(L, -1));
                if (lua_toboolean(L, -1)) {
                    ++modes;
                    playback.mode = key[0] == 'l' ? PlayMode::Loop : key[0] == 'o' ? PlayMode::Once : PlayMode::PingPong;
                }
            } else if (!std::strcmp(key, "speed")) {
                playback.speed = check_finite_number(L, -1, "stamp:play option speed");
            } else if (!std::strcmp(key, "offset")) {
                playback.offset_seconds = check_finite_number(L, -1, "stamp:play option offset");
            } else if (!std::strcmp(key, "start")) {
                playback.start_frame = check_finite_number(L, -1, "stamp:play option start");
            } else {
                return raise_script_error(L, "stamp:play: unknown option '%s' (loop, once, pingpong, speed, offset, start)",
                                          key);
            }
            lua_pop(L, 1);
        }
    }
    if (modes > 1) return raise_script_error(L, "stamp:play: choose one of loop, once, pingpong");
    s->draft.clip = clip;
    s->draft.clip_time = clip_time_at(playback, s->frame, s->fps, clip->duration_seconds);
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
        case kParams:
            if (s->params_ref == LUA_NOREF) {
                lua_newtable(L);
                lua_pushvalue(L, -1);
                s->params_ref = luaL_ref(L, LUA_REGISTRYINDEX);
            } else {
                lua_rawgeti(L, LUA_REGISTRYINDEX, s->params_ref);
            }
            return 1;
        case kState: lua_rawgeti(L, LUA_REGISTRYINDEX, s->state_ref); return 1;
        case kPlay: lua_pushcfunction(L, stamp_play); return 1;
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
            if (!lua_istable(L, 3))
                return raise_script_error(L, "stamp.params must be a table, got %s", type_name(L, 3));
            if (s->params_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, s->params_ref);
            lua_pushvalue(L, 3);
            s->params_ref = luaL_ref(L, LUA_REGISTRYINDEX);
            return 0;
        case kClip:
            return raise_script_error(L, "stamp.clip is set by stamp:play(clip, options)");
        case kClipTime:
            return raise_script_error(L, "stamp.clip_time is set by stamp:play(clip, options)");
        case kState:
            return raise_script_error(L, "stamp.state cannot be replaced; set its fields instead");
        case kPlay:
        case kHold:
        case kOrient:
            return raise_script_error(L, "stamp methods cannot be replaced");
    }
    const char* key = lua_tostring(L, 2);
    return raise_script_error(L, "stamp has no field '%s' (brush, position, orientation, forward, up, scale, "
                                 "opacity, tint, visible, params, state)", key ? key : type_name(L, 2));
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
        lua_createtable(L, 0, int(std::size(kFields)));
        for (const auto& [name, field] : kFields) {
            lua_pushinteger(L, field);
            lua_setfield(L, -2, name);
        }
        lua_pushcclosure(L, r->func, 1);
        lua_setfield(L, -2, r->name);
    }
    lua_pushcfunction(L, stamp_tostring);
    lua_setfield(L, -2, "__tostring");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_rawsetp(L, LUA_REGISTRYINDEX, &kStampMeta);
}

void push_stamp(lua_State* L, StampSlot* slot) {
    auto* ud = static_cast<StampUd*>(lua_newuserdatauv(L, sizeof(StampUd), 1));
    ud->tag = uint32_t(Tag::Stamp);
    ud->slot = slot;
    lua_rawgetp(L, LUA_REGISTRYINDEX, &kStampMeta);
    lua_setmetatable(L, -2);
}

void begin_stamp(lua_State* L, StampSlot* slot, const core::ClusterTrack& track) {
    end_stamp(L, slot);
    slot->track = &track;
    slot->has_previous = false;
    lua_newtable(L);
    slot->state_ref = luaL_ref(L, LUA_REGISTRYINDEX);
}

void begin_frame(lua_State* L, StampSlot* slot, int frame) {
    slot->frame = frame;
    StampDraft& d = slot->draft;
    d = StampDraft{};
    const glm::vec3& c = slot->track->at(frame).center;
    d.position = {double(c.x), double(c.y), double(c.z)};
    if (slot->params_ref != LUA_NOREF) {
        luaL_unref(L, LUA_REGISTRYINDEX, slot->params_ref);
        slot->params_ref = LUA_NOREF;
    }
}

bool collect_params(lua_State* L, StampSlot* slot, std::vector<std::pair<std::string, double>>* params,
                    std::string* error) {
    params->clear();
    if (slot->params_ref == LUA_NOREF) return true;
    lua_rawgeti(L, LUA_REGISTRYINDEX, slot->params_ref);
    const int t = lua_gettop(L);
    lua_pushnil(L);
    while (lua_next(L, t)) {
        if (lua_type(L, -2) != LUA_TSTRING) {
            *error = std::string("stamp.params keys must be strings, got ") + type_name(L, -2);
            lua_settop(L, t - 1);
            return false;
        }
        const std::string key = lua_tostring(L, -2);
        int ok = 0;
        const double v = lua_type(L, -1) == LUA_TNUMBER ? lua_tonumberx(L, -1, &ok) : 0.0;
        if (!ok || !std::isfinite(v)) {
            *error = "stamp.params." + key + " must be a finite number, got " +
                     (ok ? std::string("a non-finite number") : std::string(type_name(L, -1)));
            lua_settop(L, t - 1);
            return false;
        }
        params->emplace_back(key, v);
        lua_pop(L, 1);
    }
    lua_settop(L, t - 1);
    std::sort(params->begin(), params->end());
    return true;
}

void end_frame(StampSlot* slot) {
    slot->has_previous = true;
    slot->previous_position = slot->draft.position;
    slot->previous_orientation = slot->draft.orientation;
    slot->previous_scale = slot->draft.scale;
}

void end_stamp(lua_State* L, StampSlot* slot) {
    if (slot->state_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, slot->state_ref);
    if (slot->params_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, slot->params_ref);
    slot->state_ref = LUA_NOREF;
    slot->params_ref = LUA_NOREF;
}

}  // namespace mstamp::stamps::lua
