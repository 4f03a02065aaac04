// Internal to stamps/lua_*.cpp: the shader math values (vec3, quat) and helper functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>

struct lua_State;

namespace mstamp::stamps {

class LuaSandbox;

namespace lua {

/// Every userdata the runtime makes starts with one of these tags. Scripts cannot make
/// userdata of their own, so the tag alone identifies a value's type cheaply.
enum class Tag : uint32_t { Vec3 = 0x56454333, Quat, Cluster, Stamp, Features, Point, PointGroup };

/// The LuaSandbox::push_cached slots of the runtime's metatables.
enum CachedSlot : int { kVec3MetaSlot = 0, kQuatMetaSlot, kClusterMetaSlot, kFeaturesMetaSlot, kStampMetaSlot };

struct Vec3 {
    double x = 0, y = 0, z = 0;
};
struct Quat {
    double w = 1, x = 0, y = 0, z = 0;
};

/// The field names of a userdata type, found by address: Lua keeps one copy of each short
/// string (every field name is one, at most 40 bytes) per state, so a key is a field name
/// exactly when lua_tostring gives the address of the copy anchored here. A lookup costs a
/// hash of that address instead of a table lookup through the Lua API.
struct FieldTable {
    static constexpr size_t kSlots = 128;
    const char* keys[kSlots] = {};
    int fields[kSlots] = {};

    static size_t slot_of(const char* key) {
        return size_t((uintptr_t(key) >> 3) * 0x9E3779B97F4A7C15ull >> 57);  // top 7 bits
    }
    /// The field of the string at `key`, or 0 when it names none.
    int find(const char* key) const {
        for (size_t i = slot_of(key);; i = (i + 1) % kSlots) {
            if (keys[i] == key) return fields[i];
            if (!keys[i]) return 0;
        }
    }
};

/// Pushes a new FieldTable userdata of `names` (name, field > 0), whose user value anchors the
/// name strings so their addresses stay valid.
void push_field_table(lua_State* L, const std::pair<const char*, int>* names, size_t count);

/// The field named by the string at stack `key_index` in the FieldTable at `table_index`
/// (e.g. lua_upvalueindex(1)), or 0 (any other key, or not a string).
int find_field(lua_State* L, int table_index, int key_index);

/// The tag of the userdata at `index`, or 0 for anything else.
uint32_t tag_of(lua_State* L, int index);
/// "vec3", "quat", "cluster", ... or Lua's own type name.
const char* type_name(lua_State* L, int index);

void push_vec3(lua_State* L, const Vec3& v);
void push_quat(lua_State* L, const Quat& q);
/// The vec3 at `index`, or nullptr.
const Vec3* to_vec3(lua_State* L, int index);
const Quat* to_quat(lua_State* L, int index);
/// The vec3 at `index` or a script error naming `what` ("stamp.position").
Vec3 check_vec3(lua_State* L, int index, const char* what);
Quat check_quat(lua_State* L, int index, const char* what);
/// A finite number at `index` or a script error naming `what`.
double check_finite_number(lua_State* L, int index, const char* what);

/// Rotation taking the canonical axes (+Z forward, +Y up) to `forward` and `up` (up is made
/// orthogonal to forward; when they are parallel any perpendicular up is used).
/// Returns false when forward is zero or not finite.
bool quat_from_forward_up(const Vec3& forward, const Vec3& up, Quat* out);
Quat quat_multiply(const Quat& a, const Quat& b);
Quat quat_inverse(const Quat& q);
Vec3 quat_rotate(const Quat& q, const Vec3& v);

/// Adds vec3, quat, dot, cross, length, distance, normalize, lerp, slerp, smoothstep,
/// clamp, remap, rand and noise to the sandbox's library.
void register_math(LuaSandbox& sandbox);

}  // namespace lua
}  // namespace mstamp::stamps
