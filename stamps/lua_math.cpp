// Shader math for Lua: vec3 and quat userdata with light metatables, and helper functions.
#include "stamps/lua_math.h"

#include <cmath>
#include <cstring>
#include <new>

#include <lua.hpp>

#include "core/error.h"
#include "stamps/lua_sandbox.h"
#include "stamps/noise.h"

namespace mstamp::stamps::lua {

namespace {

struct VecUd {
    uint32_t tag;
    Vec3 v;
};
struct QuatUd {
    uint32_t tag;
    Quat q;
};


Vec3 add(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 mul(const Vec3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double length(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 normalize(const Vec3& a) {
    const double l = length(a);
    return l > 0.0 ? mul(a, 1.0 / l) : Vec3{0, 0, 0};
}

Quat normalize(const Quat& q) {
    const double l = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    if (!(l > 0.0)) return Quat{};
    return {q.w / l, q.x / l, q.y / l, q.z / l};
}

Quat slerp(Quat a, Quat b, double t) {
    double c = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
    if (c < 0.0) {  // the short way round
        b = {-b.w, -b.x, -b.y, -b.z};
        c = -c;
    }
    double wa, wb;
    if (c > 0.9995) {
        wa = 1.0 - t;
        wb = t;
    } else {
        const double angle = std::acos(c), s = std::sin(angle);
        wa = std::sin((1.0 - t) * angle) / s;
        wb = std::sin(t * angle) / s;
    }
    return normalize(Quat{wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z});
}

Vec3 arg_vec3(lua_State* L, int index, const char* fn) {
    const Vec3* v = to_vec3(L, index);
    if (!v) raise_script_error(L, "%s: argument %d must be a vec3, got %s", fn, index, type_name(L, index));
    return *v;
}

double arg_number(lua_State* L, int index, const char* fn) {
    int ok = 0;
    const double d = lua_tonumberx(L, index, &ok);
    if (!ok) raise_script_error(L, "%s: argument %d must be a number, got %s", fn, index, type_name(L, index));
    return d;
}

Quat arg_quat(lua_State* L, int index, const char* fn) {
    const Quat* q = to_quat(L, index);
    if (!q) raise_script_error(L, "%s: argument %d must be a quat, got %s", fn, index, type_name(L, index));
    return *q;
}

// ---- vec3 ----

int l_vec3(lua_State* L) {
    const int n = lua_gettop(L);
    if (n == 0) push_vec3(L, {0, 0, 0});
    else if (n == 1 && to_vec3(L, 1)) push_vec3(L, *to_vec3(L, 1));
    else if (n == 1) {
        const double s = arg_number(L, 1, "vec3");
        push_vec3(L, {s, s, s});
    } else {
        push_vec3(L, {arg_number(L, 1, "vec3"), arg_number(L, 2, "vec3"), arg_number(L, 3, "vec3")});
    }
    return 1;
}

int l_dot(lua_State* L) {
    lua_pushnumber(L, dot(arg_vec3(L, 1, "dot"), arg_vec3(L, 2, "dot")));
    return 1;
}
int l_cross(lua_State* L) {
    push_vec3(L, cross(arg_vec3(L, 1, "cross"), arg_vec3(L, 2, "cross")));
    return 1;
}
int l_length(lua_State* L) {
    lua_pushnumber(L, length(arg_vec3(L, 1, "length")));
    return 1;
}
int l_distance(lua_State* L) {
    lua_pushnumber(L, length(sub(arg_vec3(L, 1, "distance"), arg_vec3(L, 2, "distance"))));
    return 1;
}
int l_normalize(lua_State* L) {
    push_vec3(L, normalize(arg_vec3(L, 1, "normalize")));
    return 1;
}

int l_lerp(lua_State* L) {
    const double t = arg_number(L, 3, "lerp");
    if (const Vec3* a = to_vec3(L, 1)) {
        const Vec3 b = arg_vec3(L, 2, "lerp");
        push_vec3(L, add(*a, mul(sub(b, *a), t)));
    } else if (to_quat(L, 1)) {
        push_quat(L, slerp(*to_quat(L, 1), arg_quat(L, 2, "lerp"), t));
    } else {
        const double a = arg_number(L, 1, "lerp"), b = arg_number(L, 2, "lerp");
        lua_pushnumber(L, a + (b - a) * t);
    }
    return 1;
}

Vec3 operand(lua_State* L, int index, const char* op, bool* is_number, double* number) {
    if (const Vec3* v = to_vec3(L, index)) {
        *is_number = false;
        return *v;
    }
    int ok = 0;
    *number = lua_tonumberx(L, index, &ok);
    if (!ok) raise_script_error(L, "vec3 %s: expected a vec3 or a number, got %s", op, type_name(L, index));
    *is_number = true;
    return {*number, *number, *number};
}

int vec_add(lua_State* L) {
    push_vec3(L, add(arg_vec3(L, 1, "vec3 +"), arg_vec3(L, 2, "vec3 +")));
    return 1;
}
int vec_sub(lua_State* L) {
    push_vec3(L, sub(arg_vec3(L, 1, "vec3 -"), arg_vec3(L, 2, "vec3 -")));
    return 1;
}
int vec_mul(lua_State* L) {
    bool na, nb;
    double sa, sb;
    const Vec3 a = operand(L, 1, "*", &na, &sa), b = operand(L, 2, "*", &nb, &sb);
    push_vec3(L, {a.x * b.x, a.y * b.y, a.z * b.z});
    return 1;
}
int vec_div(lua_State* L) {
    bool na, nb;
    double sa, sb;
    const Vec3 a = operand(L, 1, "/", &na, &sa), b = operand(L, 2, "/", &nb, &sb);
    push_vec3(L, {a.x / b.x, a.y / b.y, a.z / b.z});
    return 1;
}
int vec_unm(lua_State* L) {
    push_vec3(L, mul(arg_vec3(L, 1, "vec3 -"), -1.0));
    return 1;
}
int vec_eq(lua_State* L) {
    const Vec3* a = to_vec3(L, 1);
    const Vec3* b = to_vec3(L, 2);
    lua_pushboolean(L, a && b && a->x == b->x && a->y == b->y && a->z == b->z);
    return 1;
}
int vec_tostring(lua_State* L) {
    const Vec3 v = *to_vec3(L, 1);
    lua_pushfstring(L, "vec3(%f, %f, %f)", v.x, v.y, v.z);
    return 1;
}

int vec_index(lua_State* L) {
    const Vec3& v = *to_vec3(L, 1);
    size_t n = 0;
    const char* k = lua_tolstring(L, 2, &n);
    if (k && n == 1) {
        switch (k[0]) {
            case 'x': lua_pushnumber(L, v.x); return 1;
            case 'y': lua_pushnumber(L, v.y); return 1;
            case 'z': lua_pushnumber(L, v.z); return 1;
            default: break;
        }
    }
    if (k) {
        if (!std::strcmp(k, "length")) { lua_pushcfunction(L, l_length); return 1; }
        if (!std::strcmp(k, "normalize")) { lua_pushcfunction(L, l_normalize); return 1; }
        if (!std::strcmp(k, "dot")) { lua_pushcfunction(L, l_dot); return 1; }
        if (!std::strcmp(k, "cross")) { lua_pushcfunction(L, l_cross); return 1; }
        if (!std::strcmp(k, "lerp")) { lua_pushcfunction(L, l_lerp); return 1; }
        if (!std::strcmp(k, "distance")) { lua_pushcfunction(L, l_distance); return 1; }
    }
    return raise_script_error(L, "vec3 has no field '%s' (x, y, z, length, normalize, dot, cross, lerp, distance)",
                              k ? k : luaL_typename(L, 2));
}

int vec_newindex(lua_State* L) {
    return raise_script_error(L, "vec3 values are immutable: build a new one with vec3(x, y, z)");
}

// ---- quat ----

int l_quat(lua_State* L) {
    // quat(w, x, y, z), called through the quat table's __call (argument 1 is the table).
    const int n = lua_gettop(L) - 1;
    if (n == 0) push_quat(L, Quat{});
    else
        push_quat(L, normalize(Quat{arg_number(L, 2, "quat"), arg_number(L, 3, "quat"), arg_number(L, 4, "quat"),
                                    arg_number(L, 5, "quat")}));
    return 1;
}

int l_quat_axis_angle(lua_State* L) {
    const Vec3 axis = normalize(arg_vec3(L, 1, "quat.axis_angle"));
    const double angle = arg_number(L, 2, "quat.axis_angle");
    if (length(axis) == 0.0) return raise_script_error(L, "quat.axis_angle: the axis is zero");
    const double s = std::sin(angle * 0.5);
    push_quat(L, Quat{std::cos(angle * 0.5), axis.x * s, axis.y * s, axis.z * s});
    return 1;
}

int l_quat_from_forward_up(lua_State* L) {
    const Vec3 f = arg_vec3(L, 1, "quat.from_forward_up");
    const Vec3 u = lua_isnoneornil(L, 2) ? Vec3{0, 1, 0} : arg_vec3(L, 2, "quat.from_forward_up");
    Quat q;
    if (!quat_from_forward_up(f, u, &q)) return raise_script_error(L, "quat.from_forward_up: forward is zero");
    push_quat(L, q);
    return 1;
}

int l_slerp(lua_State* L) {
    push_quat(L, slerp(arg_quat(L, 1, "slerp"), arg_quat(L, 2, "slerp"), arg_number(L, 3, "slerp")));
    return 1;
}
int l_rotate(lua_State* L) {
    push_vec3(L, quat_rotate(arg_quat(L, 1, "rotate"), arg_vec3(L, 2, "rotate")));
    return 1;
}
int l_inverse(lua_State* L) {
    push_quat(L, quat_inverse(arg_quat(L, 1, "inverse")));
    return 1;
}

int quat_mul(lua_State* L) {
    const Quat a = arg_quat(L, 1, "quat *");
    if (const Vec3* v = to_vec3(L, 2)) push_vec3(L, quat_rotate(a, *v));
    else push_quat(L, quat_multiply(a, arg_quat(L, 2, "quat *")));
    return 1;
}
int quat_eq(lua_State* L) {
    const Quat* a = to_quat(L, 1);
    const Quat* b = to_quat(L, 2);
    lua_pushboolean(L, a && b && a->w == b->w && a->x == b->x && a->y == b->y && a->z == b->z);
    return 1;
}
int quat_tostring(lua_State* L) {
    const Quat q = *to_quat(L, 1);
    lua_pushfstring(L, "quat(%f, %f, %f, %f)", q.w, q.x, q.y, q.z);
    return 1;
}
int quat_index(lua_State* L) {
    const Quat& q = *to_quat(L, 1);
    size_t n = 0;
    const char* k = lua_tolstring(L, 2, &n);
    if (k && n == 1) {
        switch (k[0]) {
            case 'w': lua_pushnumber(L, q.w); return 1;
            case 'x': lua_pushnumber(L, q.x); return 1;
            case 'y': lua_pushnumber(L, q.y); return 1;
            case 'z': lua_pushnumber(L, q.z); return 1;
            default: break;
        }
    }
    if (k) {
        if (!std::strcmp(k, "rotate")) { lua_pushcfunction(L, l_rotate); return 1; }
        if (!std::strcmp(k, "slerp")) { lua_pushcfunction(L, l_slerp); return 1; }
        if (!std::strcmp(k, "inverse")) { lua_pushcfunction(L, l_inverse); return 1; }
    }
    return raise_script_error(L, "quat has no field '%s' (w, x, y, z, rotate, slerp, inverse)",
                              k ? k : luaL_typename(L, 2));
}
int quat_newindex(lua_State* L) {
    return raise_script_error(L, "quat values are immutable: build a new one with quat(w, x, y, z)");
}

// ---- scalar helpers ----

int l_smoothstep(lua_State* L) {
    const double e0 = arg_number(L, 1, "smoothstep"), e1 = arg_number(L, 2, "smoothstep");
    const double x = arg_number(L, 3, "smoothstep");
    double t = e1 != e0 ? (x - e0) / (e1 - e0) : (x < e0 ? 0.0 : 1.0);
    t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    lua_pushnumber(L, t * t * (3.0 - 2.0 * t));
    return 1;
}
int l_clamp(lua_State* L) {
    const double x = arg_number(L, 1, "clamp"), lo = arg_number(L, 2, "clamp"), hi = arg_number(L, 3, "clamp");
    lua_pushnumber(L, x < lo ? lo : x > hi ? hi : x);
    return 1;
}
int l_remap(lua_State* L) {
    // remap(x, from_lo, from_hi, to_lo, to_hi): linear, not clamped.
    const double x = arg_number(L, 1, "remap"), a0 = arg_number(L, 2, "remap"), a1 = arg_number(L, 3, "remap");
    const double b0 = arg_number(L, 4, "remap"), b1 = arg_number(L, 5, "remap");
    if (a1 == a0) return raise_script_error(L, "remap: the source range is empty");
    lua_pushnumber(L, b0 + (x - a0) / (a1 - a0) * (b1 - b0));
    return 1;
}

uint64_t rand_key(lua_State* L, int index) {
    if (lua_isinteger(L, index)) return uint64_t(lua_tointeger(L, index));
    const double d = arg_number(L, index, "rand");
    if (d == std::floor(d) && std::fabs(d) < 9e15) return uint64_t(int64_t(d));
    uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    return bits ^ 0x5bd1e995u;
}

int l_rand(lua_State* L) {
    // rand(seed, k [, lo, hi]): uniform in [0, 1) or [lo, hi), a pure function of its arguments.
    const double u = hashed_uniform(int64_t(rand_key(L, 1)), rand_key(L, 2));
    if (lua_gettop(L) >= 4) {
        const double lo = arg_number(L, 3, "rand"), hi = arg_number(L, 4, "rand");
        lua_pushnumber(L, lo + (hi - lo) * u);
    } else {
        lua_pushnumber(L, u);
    }
    return 1;
}

int l_noise(lua_State* L) {
    // noise(v) or noise(x, y, z): gradient noise in about [-1, 1].
    if (const Vec3* v = to_vec3(L, 1)) lua_pushnumber(L, gradient_noise(v->x, v->y, v->z));
    else
        lua_pushnumber(L, gradient_noise(arg_number(L, 1, "noise"), lua_isnoneornil(L, 2) ? 0.0 : arg_number(L, 2, "noise"),
                                         lua_isnoneornil(L, 3) ? 0.0 : arg_number(L, 3, "noise")));
    return 1;
}

void make_metatable(lua_State* L, int slot, const luaL_Reg* fns) {
    lua_newtable(L);
    luaL_setfuncs(L, fns, 0);
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    LuaSandbox::set_cached(L, slot);
}

}  // namespace

void push_field_table(lua_State* L, const std::pair<const char*, int>* names, size_t count) {
    MSTAMP_CHECK(count < FieldTable::kSlots / 2);
    auto* table = new (lua_newuserdatauv(L, sizeof(FieldTable), 1)) FieldTable;
    lua_createtable(L, int(count), 0);  // the anchored names
    for (size_t n = 0; n < count; ++n) {
        const char* key = lua_pushstring(L, names[n].first);
        MSTAMP_CHECK(std::strlen(key) <= 40 && names[n].second > 0);  // short strings are interned
        lua_rawseti(L, -2, lua_Integer(n + 1));
        size_t i = FieldTable::slot_of(key);
        while (table->keys[i]) i = (i + 1) % FieldTable::kSlots;
        table->keys[i] = key;
        table->fields[i] = names[n].second;
    }
    lua_setiuservalue(L, -2, 1);
}

int find_field(lua_State* L, int table_index, int key_index) {
    if (lua_type(L, key_index) != LUA_TSTRING) return 0;
    return static_cast<const FieldTable*>(lua_touserdata(L, table_index))->find(lua_tostring(L, key_index));
}

uint32_t tag_of(lua_State* L, int index) {
    if (lua_type(L, index) != LUA_TUSERDATA) return 0;
    return *static_cast<const uint32_t*>(lua_touserdata(L, index));
}

const char* type_name(lua_State* L, int index) {
    switch (Tag(tag_of(L, index))) {
        case Tag::Vec3: return "vec3";
        case Tag::Quat: return "quat";
        case Tag::Cluster: return "cluster";
        case Tag::Stamp: return "stamp";
        case Tag::Features: return "features";
        case Tag::Point: return "point";
        case Tag::PointGroup: return "point group";
    }
    return luaL_typename(L, index);
}

void push_vec3(lua_State* L, const Vec3& v) {
    auto* ud = static_cast<VecUd*>(lua_newuserdatauv(L, sizeof(VecUd), 0));
    ud->tag = uint32_t(Tag::Vec3);
    ud->v = v;
    LuaSandbox::push_cached(L, kVec3MetaSlot);
    lua_setmetatable(L, -2);
}

void push_quat(lua_State* L, const Quat& q) {
    auto* ud = static_cast<QuatUd*>(lua_newuserdatauv(L, sizeof(QuatUd), 0));
    ud->tag = uint32_t(Tag::Quat);
    ud->q = q;
    LuaSandbox::push_cached(L, kQuatMetaSlot);
    lua_setmetatable(L, -2);
}

const Vec3* to_vec3(lua_State* L, int index) {
    return tag_of(L, index) == uint32_t(Tag::Vec3) ? &static_cast<const VecUd*>(lua_touserdata(L, index))->v
                                                   : nullptr;
}

const Quat* to_quat(lua_State* L, int index) {
    return tag_of(L, index) == uint32_t(Tag::Quat) ? &static_cast<const QuatUd*>(lua_touserdata(L, index))->q
                                                   : nullptr;
}

Vec3 check_vec3(lua_State* L, int index, const char* what) {
    const Vec3* v = to_vec3(L, index);
    if (!v) raise_script_error(L, "%s must be a vec3, got %s", what, type_name(L, index));
    if (!std::isfinite(v->x) || !std::isfinite(v->y) || !std::isfinite(v->z))
        raise_script_error(L, "%s is not finite (%f, %f, %f)", what, v->x, v->y, v->z);
    return *v;
}

Quat check_quat(lua_State* L, int index, const char* what) {
    const Quat* q = to_quat(L, index);
    if (!q) raise_script_error(L, "%s must be a quat, got %s", what, type_name(L, index));
    if (!std::isfinite(q->w) || !std::isfinite(q->x) || !std::isfinite(q->y) || !std::isfinite(q->z))
        raise_script_error(L, "%s is not finite", what);
    return normalize(*q);
}

double check_finite_number(lua_State* L, int index, const char* what) {
    int ok = 0;
    const double d = lua_type(L, index) == LUA_TNUMBER ? lua_tonumberx(L, index, &ok) : 0.0;
    if (!ok) raise_script_error(L, "%s must be a number, got %s", what, type_name(L, index));
    if (!std::isfinite(d)) raise_script_error(L, "%s is not finite (%f)", what, d);
    return d;
}

bool quat_from_forward_up(const Vec3& forward, const Vec3& up, Quat* out) {
    const Vec3 f = normalize(forward);
    if (!(length(f) > 0.5)) return false;
    Vec3 u = sub(up, mul(f, dot(up, f)));
    if (!(length(u) > 1e-9 * (1.0 + length(up)))) {
        // Up parallel to forward (or zero): any perpendicular will do; prefer world +Y.
        const Vec3 helper = std::fabs(f.y) < 0.9 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
        u = sub(helper, mul(f, dot(helper, f)));
    }
    u = normalize(u);
    const Vec3 x = cross(u, f);
    // Rotation matrix with columns (x, u, f) → quaternion (Shepperd's method).
    const double m00 = x.x, m11 = u.y, m22 = f.z;
    const double trace = m00 + m11 + m22;
    Quat q;
    if (trace > 0.0) {
        const double s = std::sqrt(trace + 1.0) * 2.0;
        q = {0.25 * s, (u.z - f.y) / s, (f.x - x.z) / s, (x.y - u.x) / s};
    } else if (m00 > m11 && m00 > m22) {
        const double s = std::sqrt(1.0 + m00 - m11 - m22) * 2.0;
        q = {(u.z - f.y) / s, 0.25 * s, (u.x + x.y) / s, (f.x + x.z) / s};
    } else if (m11 > m22) {
        const double s = std::sqrt(1.0 + m11 - m00 - m22) * 2.0;
        q = {(f.x - x.z) / s, (u.x + x.y) / s, 0.25 * s, (f.y + u.z) / s};
    } else {
        const double s = std::sqrt(1.0 + m22 - m00 - m11) * 2.0;
        q = {(x.y - u.x) / s, (f.x + x.z) / s, (f.y + u.z) / s, 0.25 * s};
    }
    if (q.w < 0.0) q = {-q.w, -q.x, -q.y, -q.z};
    *out = normalize(q);
    return true;
}

Quat quat_multiply(const Quat& a, const Quat& b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Quat quat_inverse(const Quat& q) { return normalize(Quat{q.w, -q.x, -q.y, -q.z}); }

Vec3 quat_rotate(const Quat& q, const Vec3& v) {
    // v + 2w(r × v) + 2 r × (r × v), r the vector part.
    const Vec3 r{q.x, q.y, q.z};
    const Vec3 t = mul(cross(r, v), 2.0);
    return add(add(v, mul(t, q.w)), cross(r, t));
}

void register_math(LuaSandbox& sandbox) {
    lua_State* L = sandbox.state();
    static const luaL_Reg vec_meta[] = {{"__index", vec_index}, {"__newindex", vec_newindex}, {"__add", vec_add},
                                        {"__sub", vec_sub},     {"__mul", vec_mul},           {"__div", vec_div},
                                        {"__unm", vec_unm},     {"__eq", vec_eq},             {"__tostring", vec_tostring},
                                        {nullptr, nullptr}};
    make_metatable(L, kVec3MetaSlot, vec_meta);
    static const luaL_Reg quat_meta[] = {{"__index", quat_index}, {"__newindex", quat_newindex},
                                         {"__mul", quat_mul},     {"__eq", quat_eq},
                                         {"__tostring", quat_tostring}, {nullptr, nullptr}};
    make_metatable(L, kQuatMetaSlot, quat_meta);

    static const luaL_Reg globals[] = {{"vec3", l_vec3},         {"dot", l_dot},           {"cross", l_cross},
                                       {"length", l_length},     {"distance", l_distance}, {"normalize", l_normalize},
                                       {"lerp", l_lerp},         {"slerp", l_slerp},       {"rotate", l_rotate},
                                       {"smoothstep", l_smoothstep}, {"clamp", l_clamp},   {"remap", l_remap},
                                       {"rand", l_rand},         {"noise", l_noise},       {nullptr, nullptr}};
    for (const luaL_Reg* r = globals; r->name; ++r) {
        lua_pushcfunction(L, r->func);
        sandbox.set_library_value(r->name);
    }
    // quat is a table: quat(w, x, y, z), quat.identity(), quat.axis_angle(axis, radians),
    // quat.from_forward_up(forward, up), quat.slerp(a, b, t).
    lua_newtable(L);
    lua_pushcfunction(L, l_quat_axis_angle);
    lua_setfield(L, -2, "axis_angle");
    lua_pushcfunction(L, l_quat_from_forward_up);
    lua_setfield(L, -2, "from_forward_up");
    lua_pushcfunction(L, l_slerp);
    lua_setfield(L, -2, "slerp");
    lua_pushcfunction(L, [](lua_State* S) -> int {
        push_quat(S, Quat{});
        return 1;
    });
    lua_setfield(L, -2, "identity");
    lua_newtable(L);  // the proxy scripts see, so the functions cannot be replaced
    lua_insert(L, -2);
    lua_newtable(L);
    lua_insert(L, -2);
    lua_setfield(L, -2, "__index");
    lua_pushcfunction(L, l_quat);
    lua_setfield(L, -2, "__call");
    lua_pushcfunction(L, [](lua_State* S) -> int { return raise_script_error(S, "the quat table is read-only"); });
    lua_setfield(L, -2, "__newindex");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_setmetatable(L, -2);
    sandbox.set_library_value("quat");
}

}  // namespace mstamp::stamps::lua
