// The cluster view: a small userdata whose __index reads the tracks in place, so reading
// cluster.radius allocates nothing and cluster.center one vec3.
#include "stamps/lua_cluster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <lua.hpp>

#include "stamps/lua_math.h"
#include "stamps/lua_sandbox.h"

namespace mstamp::stamps::lua {

namespace {

struct ClusterUd {
    uint32_t tag;
    const TrackIndex* index;
    const core::ClusterTrack* track;
    int frame;
};

struct FeaturesUd {
    uint32_t tag;
    const TrackIndex* index;
    const core::ClusterSample* sample;
};

const char kClusterMeta = 0;
const char kFeaturesMeta = 0;

enum Field {
    kId = 1, kFrame, kAlive, kAge, kBirth, kDeath, kLifetime, kTime, kFps, kCenter, kRadius, kVelocity,
    kSpeed, kPointVelocity, kClusterVelocity, kNormal, kCount, kTrajectoryCurvature, kFeatures, kAt,
    kSplitFrom, kMergeInto, kFramesSinceDeath, kFramesToBirth
};

const std::pair<const char*, Field> kFields[] = {
    {"id", kId}, {"frame", kFrame}, {"alive", kAlive}, {"age", kAge}, {"birth", kBirth}, {"death", kDeath},
    {"lifetime", kLifetime}, {"time", kTime}, {"fps", kFps}, {"center", kCenter}, {"radius", kRadius},
    {"velocity", kVelocity}, {"speed", kSpeed}, {"point_velocity", kPointVelocity},
    {"cluster_velocity", kClusterVelocity}, {"normal", kNormal}, {"count", kCount},
    {"trajectory_curvature", kTrajectoryCurvature}, {"features", kFeatures}, {"at", kAt},
    {"split_from", kSplitFrom}, {"merge_into", kMergeInto}, {"frames_since_death", kFramesSinceDeath},
    {"frames_to_birth", kFramesToBirth}};

Vec3 to_vec(const glm::vec3& v) { return {double(v.x), double(v.y), double(v.z)}; }

ClusterUd* cluster_ud(lua_State* L, int index) {
    if (tag_of(L, index) != uint32_t(Tag::Cluster)) return nullptr;
    return static_cast<ClusterUd*>(lua_touserdata(L, index));
}

int cluster_at(lua_State* L) {
    const ClusterUd* c = cluster_ud(L, 1);
    if (!c) return raise_script_error(L, "cluster:at(frame): call it with ':' on a cluster");
    int ok = 0;
    const lua_Number f = lua_tonumberx(L, 2, &ok);
    if (!ok) return raise_script_error(L, "cluster:at(frame): frame must be a number, got %s", type_name(L, 2));
    const int frame = std::clamp(int(std::floor(f)), c->track->birth, c->track->death);
    push_cluster(L, *c->index, *c->track, frame);
    return 1;
}

int cluster_index(lua_State* L) {
    const ClusterUd* c = static_cast<const ClusterUd*>(lua_touserdata(L, 1));
    lua_pushvalue(L, 2);
    const int field = lua_rawget(L, lua_upvalueindex(1)) == LUA_TNUMBER ? int(lua_tointeger(L, -1)) : 0;
    lua_pop(L, 1);
    const core::ClusterTrack& t = *c->track;
    const int frame = c->frame;
    switch (Field(field)) {
        case kId: lua_pushinteger(L, t.id); return 1;
        case kFrame: lua_pushinteger(L, frame); return 1;
        case kAlive: lua_pushboolean(L, t.is_alive(frame)); return 1;
        case kAge: lua_pushinteger(L, frame - t.birth); return 1;
        case kBirth: lua_pushinteger(L, t.birth); return 1;
        case kDeath: lua_pushinteger(L, t.death); return 1;
        case kLifetime: lua_pushinteger(L, t.death - t.birth + 1); return 1;
        case kTime: lua_pushnumber(L, double(frame) / c->index->tracks().fps); return 1;
        case kFps: lua_pushnumber(L, c->index->tracks().fps); return 1;
        case kCenter: push_vec3(L, to_vec(t.at(frame).center)); return 1;
        case kRadius: lua_pushnumber(L, double(t.at(frame).radius)); return 1;
        case kVelocity: push_vec3(L, to_vec(t.at(frame).velocity)); return 1;
        case kSpeed: {
            const glm::vec3& v = t.at(frame).velocity;
            lua_pushnumber(L, std::sqrt(double(v.x * v.x + v.y * v.y + v.z * v.z)));
            return 1;
        }
        case kPointVelocity: push_vec3(L, to_vec(t.at(frame).point_velocity)); return 1;
        case kClusterVelocity: push_vec3(L, to_vec(t.at(frame).cluster_velocity)); return 1;
        case kNormal: push_vec3(L, to_vec(t.at(frame).normal)); return 1;
        case kCount: lua_pushinteger(L, t.at(frame).count); return 1;
        case kTrajectoryCurvature: lua_pushnumber(L, double(t.at(frame).trajectory_curvature)); return 1;
        case kFeatures: {
            auto* f = static_cast<FeaturesUd*>(lua_newuserdatauv(L, sizeof(FeaturesUd), 0));
            f->tag = uint32_t(Tag::Features);
            f->index = c->index;
            f->sample = &t.at(frame);
            lua_rawgetp(L, LUA_REGISTRYINDEX, &kFeaturesMeta);
            lua_setmetatable(L, -2);
            return 1;
        }
        case kAt: lua_pushcfunction(L, cluster_at); return 1;
        case kSplitFrom:
        case kMergeInto: {
            const std::optional<int>& other = field == kSplitFrom ? t.split_from : t.merge_into;
            const core::ClusterTrack* o = other ? c->index->find(*other) : nullptr;
            if (o) push_cluster(L, *c->index, *o, frame);
            else lua_pushnil(L);
            return 1;
        }
        case kFramesSinceDeath: lua_pushinteger(L, frame > t.death ? frame - t.death : 0); return 1;
        case kFramesToBirth: lua_pushinteger(L, frame < t.birth ? t.birth - frame : 0); return 1;
    }
    const char* key = lua_tostring(L, 2);
    return raise_script_error(L, "cluster has no field '%s'", key ? key : type_name(L, 2));
}

int cluster_newindex(lua_State* L) {
    const char* key = lua_tostring(L, 2);
    return raise_script_error(L, "cluster is read-only (assigning '%s'); keep values in stamp.state",
                              key ? key : type_name(L, 2));
}

int cluster_tostring(lua_State* L) {
    const ClusterUd* c = static_cast<const ClusterUd*>(lua_touserdata(L, 1));
    lua_pushfstring(L, "cluster(%d, frame %d)", c->track->id, c->frame);
    return 1;
}

int cluster_eq(lua_State* L) {
    const ClusterUd* a = cluster_ud(L, 1);
    const ClusterUd* b = cluster_ud(L, 2);
    lua_pushboolean(L, a && b && a->track == b->track && a->frame == b->frame);
    return 1;
}

int features_index(lua_State* L) {
    const FeaturesUd* f = static_cast<const FeaturesUd*>(lua_touserdata(L, 1));
    size_t n = 0;
    const char* key = lua_tolstring(L, 2, &n);
    const std::vector<std::string>& names = f->index->tracks().feature_names;
    if (key) {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i].size() == n && std::memcmp(names[i].data(), key, n) == 0) {
                lua_pushnumber(L, i < f->sample->features.size() ? double(f->sample->features[i]) : 0.0);
                return 1;
            }
    }
    // Name what there is, so a typo is found at once (the list is short).
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (size_t i = 0; i < names.size(); ++i) {
        if (i) luaL_addstring(&b, ", ");
        luaL_addlstring(&b, names[i].data(), names[i].size());
    }
    luaL_pushresult(&b);
    return raise_script_error(L, "cluster.features has no feature '%s' (tracks have: %s)",
                              key ? key : type_name(L, 2), names.empty() ? "none" : lua_tostring(L, -1));
}

}  // namespace

TrackIndex::TrackIndex(const core::Tracks& tracks) : m_tracks(&tracks) {
    m_by_id.reserve(tracks.clusters.size());
    for (size_t i = 0; i < tracks.clusters.size(); ++i) m_by_id.emplace_back(tracks.clusters[i].id, int(i));
    std::sort(m_by_id.begin(), m_by_id.end());
}

const core::ClusterTrack* TrackIndex::find(int id) const {
    auto it = std::lower_bound(m_by_id.begin(), m_by_id.end(), std::make_pair(id, -1));
    if (it == m_by_id.end() || it->first != id) return nullptr;
    return &m_tracks->clusters[size_t(it->second)];
}

void register_cluster(LuaSandbox& sandbox) {
    lua_State* L = sandbox.state();
    lua_newtable(L);
    lua_createtable(L, 0, int(std::size(kFields)));
    for (const auto& [name, field] : kFields) {
        lua_pushinteger(L, field);
        lua_setfield(L, -2, name);
    }
    lua_pushcclosure(L, cluster_index, 1);
    lua_setfield(L, -2, "__index");
    lua_pushcfunction(L, cluster_newindex);
    lua_setfield(L, -2, "__newindex");
    lua_pushcfunction(L, cluster_tostring);
    lua_setfield(L, -2, "__tostring");
    lua_pushcfunction(L, cluster_eq);
    lua_setfield(L, -2, "__eq");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_rawsetp(L, LUA_REGISTRYINDEX, &kClusterMeta);

    lua_newtable(L);
    lua_pushcfunction(L, features_index);
    lua_setfield(L, -2, "__index");
    lua_pushcfunction(L, cluster_newindex);
    lua_setfield(L, -2, "__newindex");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_rawsetp(L, LUA_REGISTRYINDEX, &kFeaturesMeta);
}

void push_cluster(lua_State* L, const TrackIndex& index, const core::ClusterTrack& track, int frame) {
    auto* c = static_cast<ClusterUd*>(lua_newuserdatauv(L, sizeof(ClusterUd), 0));
    c->tag = uint32_t(Tag::Cluster);
    c->index = &index;
    c->track = &track;
    c->frame = frame;
    lua_rawgetp(L, LUA_REGISTRYINDEX, &kClusterMeta);
    lua_setmetatable(L, -2);
}

void retarget_cluster(lua_State* L, int stack_index, const core::ClusterTrack& track, int frame) {
    ClusterUd* c = cluster_ud(L, stack_index);
    MSTAMP_CHECK(c != nullptr);
    c->track = &track;
    c->frame = frame;
}

}  // namespace mstamp::stamps::lua
