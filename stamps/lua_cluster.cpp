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


enum Field {
    kId = 1,
    kFrame,
    kAlive,
    kAge,
    kBirth,
    kDeath,
    kLifetime,
    kTime,
    kFps,
    kCenter,
    kRadius,
    kVelocity,
    kSpeed,
    kPointVelocity,
    kClusterVelocity,
    kNormal,
    kCount,
    kTrajectoryCurvature,
    kFeatures,
    kAt,
    kSplitFrom,
    kMergeInto,
    kFramesSinceDeath,
    kFramesToBirth,
    kFramesToDeath,
    kGrace,
    kFading,
    kFadeStart,
    kSupport,
    kMovingCenter,
    kSteadyRadius,
    kNeighbours,
    kNeighboursIn,
    kScreenRadius,
    kDepth
};

const std::pair<const char*, int> kFields[] = {{"id", kId},
                                                 {"frame", kFrame},
                                                 {"alive", kAlive},
                                                 {"age", kAge},
                                                 {"birth", kBirth},
                                                 {"death", kDeath},
                                                 {"lifetime", kLifetime},
                                                 {"time", kTime},
                                                 {"fps", kFps},
                                                 {"center", kCenter},
                                                 {"radius", kRadius},
                                                 {"velocity", kVelocity},
                                                 {"speed", kSpeed},
                                                 {"point_velocity", kPointVelocity},
                                                 {"cluster_velocity", kClusterVelocity},
                                                 {"normal", kNormal},
                                                 {"count", kCount},
                                                 {"trajectory_curvature", kTrajectoryCurvature},
                                                 {"features", kFeatures},
                                                 {"at", kAt},
                                                 {"split_from", kSplitFrom},
                                                 {"merge_into", kMergeInto},
                                                 {"frames_since_death", kFramesSinceDeath},
                                                 {"frames_to_birth", kFramesToBirth},
                                                 {"frames_to_death", kFramesToDeath},
                                                 {"grace", kGrace},
                                                 {"fading", kFading},
                                                 {"fade_start", kFadeStart},
                                                 {"support", kSupport},
                                                 {"moving_center", kMovingCenter},
                                                 {"steady_radius", kSteadyRadius},
                                                 {"neighbours", kNeighbours},
                                                 {"neighbours_in", kNeighboursIn},
                                                 {"screen_radius", kScreenRadius},
                                                 {"depth", kDepth}};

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

// Pushes an array of views of `found` at `frame`.
void push_views(lua_State* L, const TrackIndex& index,
                const std::vector<const core::ClusterTrack*>& found, int frame) {
    lua_createtable(L, int(found.size()), 0);
    for (size_t i = 0; i < found.size(); ++i) {
        push_cluster(L, index, *found[i], frame);
        lua_rawseti(L, -2, lua_Integer(i + 1));
    }
}

double radius_arg(lua_State* L, int arg, const char* fn) {
    int ok = 0;
    const lua_Number r = lua_tonumberx(L, arg, &ok);
    if (!ok || !std::isfinite(r) || r < 0)
        raise_script_error(L, "%s: radius must be a number >= 0, got %s", fn, type_name(L, arg));
    return r;
}

// cluster:neighbours(radius): the clusters of this layer alive at this frame within radius of
// this one's centre, nearest first.
int cluster_neighbours(lua_State* L) {
    const ClusterUd* c = cluster_ud(L, 1);
    if (!c)
        return raise_script_error(L, "cluster:neighbours(radius): call it with ':' on a cluster");
    const double radius = radius_arg(L, 2, "cluster:neighbours(radius)");
    thread_local std::vector<const core::ClusterTrack*> found;
    c->index->neighbours(c->frame, c->track->at(c->frame).center, radius, c->track, &found);
    push_views(L, *c->index, found, c->frame);
    return 1;
}

// cluster:neighbours_in(layer, radius): the same among another layer's clusters.
int cluster_neighbours_in(lua_State* L) {
    const ClusterUd* c = cluster_ud(L, 1);
    if (!c)
        return raise_script_error(
            L, "cluster:neighbours_in(layer, radius): call it with ':' on a cluster");
    if (lua_type(L, 2) != LUA_TSTRING)
        return raise_script_error(
            L, "cluster:neighbours_in(layer, radius): layer must be a string, got %s",
            type_name(L, 2));
    const double radius = radius_arg(L, 3, "cluster:neighbours_in(layer, radius)");
    const LayerDirectory* dir = c->index->directory();
    const TrackIndex* other = dir ? dir->find(lua_tostring(L, 2)) : nullptr;
    if (!other)
        return raise_script_error(
            L, "cluster:neighbours_in: no layer named '%s' (the scene has: %s)", lua_tostring(L, 2),
            dir ? dir->names().c_str() : "this layer only");
    thread_local std::vector<const core::ClusterTrack*> found;
    other->neighbours(c->frame, c->track->at(c->frame).center, radius,
                      other == c->index ? c->track : nullptr, &found);
    push_views(L, *other, found, c->frame);
    return 1;
}

int cluster_index(lua_State* L) {
    const ClusterUd* c = static_cast<const ClusterUd*>(lua_touserdata(L, 1));
    const int field = find_field(L, lua_upvalueindex(1), 2);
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
        case kScreenRadius:
        case kDepth:
            // Known when the radius was given in pixels of the render camera (radius_px).
            if (!c->index->tracks().params.screen) {
                lua_pushnil(L);
                return 1;
            }
            lua_pushnumber(L, double(field == kDepth ? t.at(frame).depth : t.at(frame).screen_radius));
            return 1;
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
            LuaSandbox::push_cached(L, kFeaturesMetaSlot);
            lua_setmetatable(L, -2);
            return 1;
        }
        case kAt: lua_pushcfunction(L, cluster_at); return 1;
        case kNeighbours:
            lua_pushcfunction(L, cluster_neighbours);
            return 1;
        case kNeighboursIn:
            lua_pushcfunction(L, cluster_neighbours_in);
            return 1;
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
        case kFramesToDeath:
            lua_pushinteger(L, frame <= t.death ? t.death - frame : 0);
            return 1;
        case kGrace:
            lua_pushboolean(L, t.is_alive(frame) && t.at(frame).grace);
            return 1;
        case kFading: {
            const int start = c->index->summary(t).fade_start;
            lua_pushboolean(L, frame >= start && frame <= t.death);
            return 1;
        }
        case kFadeStart:
            lua_pushinteger(L, c->index->summary(t).fade_start);
            return 1;
        case kSupport: {
            const double usual = c->index->summary(t).usual_count;
            lua_pushnumber(
                L, t.is_alive(frame) && usual > 0.0 ? double(t.at(frame).count) / usual : 0.0);
            return 1;
        }
        case kSteadyRadius: {
            // The latest sample not in grace, at or before this frame (births are never grace).
            int f = std::clamp(frame, t.birth, t.death);
            while (f > t.birth && t.at(f).grace) --f;
            lua_pushnumber(L, double(t.at(f).radius));
            return 1;
        }
        case kMovingCenter: {
            // Continued along the velocity before birth and after death.
            const core::ClusterSample& s = t.at(frame);
            const int off = frame < t.birth   ? frame - t.birth
                            : frame > t.death ? frame - t.death
                                              : 0;
            const double k = double(off) / c->index->tracks().fps;
            push_vec3(L, {double(s.center.x) + k * double(s.velocity.x),
                          double(s.center.y) + k * double(s.velocity.y),
                          double(s.center.z) + k * double(s.velocity.z)});
            return 1;
        }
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

double smooth(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);
}

const ClusterUd& check_cluster(lua_State* L, const char* fn) {
    const ClusterUd* c = cluster_ud(L, 1);
    if (!c)
        raise_script_error(L, "%s: the first argument must be a cluster, got %s", fn,
                           type_name(L, 1));
    return *c;
}

double check_frames(lua_State* L, int index, const char* fn) {
    int ok = 0;
    const double v = lua_tonumberx(L, index, &ok);
    if (!ok || !std::isfinite(v) || v < 0.0)
        raise_script_error(L, "%s: frames must be a number >= 0, got %s", fn, type_name(L, index));
    return v;
}

// presence(cluster, frames_in, frames_out): 0 → 1 smoothly over the frames_in frames before
// birth, 1 while alive, 1 → 0 over the frames_out frames after death.
int l_presence(lua_State* L) {
    const ClusterUd& c = check_cluster(L, "presence");
    const double in = check_frames(L, 2, "presence"), out = check_frames(L, 3, "presence");
    const int f = c.frame, b = c.track->birth, d = c.track->death;
    double x = 1.0;
    if (f < b)
        x = (double(f - b) + in + 1.0) / (in + 1.0);
    else if (f > d)
        x = (double(d - f) + out + 1.0) / (out + 1.0);
    lua_pushnumber(L, smooth(x));
    return 1;
}

// separation(cluster, frames): for a cluster split from another, 0 up to its birth, rising
// smoothly to 1 over `frames` frames after it; 1 for a cluster that did not split.
int l_separation(lua_State* L) {
    const ClusterUd& c = check_cluster(L, "separation");
    const double n = check_frames(L, 2, "separation");
    const int f = c.frame, b = c.track->birth;
    const bool split = c.track->split_from && c.index->find(*c.track->split_from);
    lua_pushnumber(L, !split ? 1.0 : f <= b ? 0.0 : n <= 0.0 ? 1.0 : smooth(double(f - b) / n));
    return 1;
}

// merging(cluster, frames): for a cluster that merges into another, 0 up to its death, rising
// smoothly to 1 over `frames` frames after it; 0 for a cluster that does not merge.
int l_merging(lua_State* L) {
    const ClusterUd& c = check_cluster(L, "merging");
    const double n = check_frames(L, 2, "merging");
    const int f = c.frame, d = c.track->death;
    const bool merges = c.track->merge_into && c.index->find(*c.track->merge_into);
    lua_pushnumber(L, !merges || f <= d ? 0.0 : n <= 0.0 ? 1.0 : smooth(double(f - d) / n));
    return 1;
}

}  // namespace

TrackIndex::TrackIndex(const core::Tracks& tracks, const LayerDirectory* directory)
    : m_tracks(&tracks), m_directory(directory) {
    m_by_id.reserve(tracks.clusters.size());
    for (size_t i = 0; i < tracks.clusters.size(); ++i) m_by_id.emplace_back(tracks.clusters[i].id, int(i));
    std::sort(m_by_id.begin(), m_by_id.end());
    m_summaries.reserve(tracks.clusters.size());
    std::vector<int> counts;
    for (const core::ClusterTrack& t : tracks.clusters) {
        TrackSummary s;
        counts.clear();
        for (const core::ClusterSample& x : t.samples)
            if (!x.grace) counts.push_back(x.count);
        if (!counts.empty()) {
            // The median (the mean of the middle two for an even count).
            std::sort(counts.begin(), counts.end());
            const size_t n = counts.size();
            s.usual_count =
                n % 2 ? double(counts[n / 2]) : 0.5 * double(counts[n / 2 - 1] + counts[n / 2]);
        }
        s.fade_start = t.death + 1;
        while (s.fade_start > t.birth && t.samples[size_t(s.fade_start - 1 - t.birth)].grace)
            --s.fade_start;
        m_summaries.push_back(s);
    }
}

void TrackIndex::neighbours(int frame, const glm::vec3& center, double radius,
                            const core::ClusterTrack* self,
                            std::vector<const core::ClusterTrack*>* out) const {
    out->clear();
    const core::Tracks& t = *m_tracks;
    if (!m_centres_ready) {
        m_centres_ready = true;
        if (t.last_frame >= t.first_frame)
            m_centres.assign(size_t(t.last_frame - t.first_frame + 1), {});
        for (size_t i = 0; i < t.clusters.size(); ++i)
            for (const core::ClusterSample& s : t.clusters[i].samples)
                if (s.frame >= t.first_frame && s.frame <= t.last_frame)
                    m_centres[size_t(s.frame - t.first_frame)].push_back(
                        {s.center.x, s.center.y, s.center.z, uint32_t(i)});
        for (std::vector<Centre>& f : m_centres)
            std::sort(f.begin(), f.end(), [](const Centre& a, const Centre& b) {
                return a.x < b.x || (a.x == b.x && a.cluster < b.cluster);
            });
    }
    if (frame < t.first_frame || frame > t.last_frame) return;
    const std::vector<Centre>& f = m_centres[size_t(frame - t.first_frame)];
    const double r2 = radius * radius;
    auto first = std::lower_bound(f.begin(), f.end(), double(center.x) - radius,
                                  [](const Centre& c, double x) { return double(c.x) < x; });
    thread_local std::vector<std::pair<double, const core::ClusterTrack*>> hits;
    hits.clear();
    for (auto it = first; it != f.end() && double(it->x) <= double(center.x) + radius; ++it) {
        const core::ClusterTrack* track = &t.clusters[it->cluster];
        if (track == self) continue;
        const double dx = double(it->x) - double(center.x), dy = double(it->y) - double(center.y),
                     dz = double(it->z) - double(center.z);
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 <= r2) hits.push_back({d2, track});
    }
    std::sort(hits.begin(), hits.end(), [](const auto& a, const auto& b) {
        return a.first < b.first || (a.first == b.first && a.second->id < b.second->id);
    });
    for (const auto& h : hits) out->push_back(h.second);
}

LayerDirectory::LayerDirectory(std::vector<std::pair<std::string, const core::Tracks*>> layers,
                               const std::string& own)
    : m_layers(std::move(layers)), m_indexes(m_layers.size()) {
    for (size_t i = 0; i < m_layers.size(); ++i)
        if (m_layers[i].first == own) m_own = i;
    MSTAMP_CHECK(m_own < m_layers.size() && m_layers[m_own].first == own);
    m_indexes[m_own] = std::make_unique<TrackIndex>(*m_layers[m_own].second, this);
}

const TrackIndex* LayerDirectory::find(const std::string& name) const {
    for (size_t i = 0; i < m_layers.size(); ++i) {
        if (m_layers[i].first != name) continue;
        if (!m_indexes[i]) m_indexes[i] = std::make_unique<TrackIndex>(*m_layers[i].second, this);
        return m_indexes[i].get();
    }
    return nullptr;
}

std::string LayerDirectory::names() const {
    std::string out;
    for (const auto& [name, tracks] : m_layers) out += (out.empty() ? "" : ", ") + name;
    return out;
}

const core::ClusterTrack* TrackIndex::find(int id) const {
    auto it = std::lower_bound(m_by_id.begin(), m_by_id.end(), std::make_pair(id, -1));
    if (it == m_by_id.end() || it->first != id) return nullptr;
    return &m_tracks->clusters[size_t(it->second)];
}

void register_cluster(LuaSandbox& sandbox) {
    lua_State* L = sandbox.state();
    lua_newtable(L);
    push_field_table(L, kFields, std::size(kFields));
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
    LuaSandbox::set_cached(L, kClusterMetaSlot);

    lua_newtable(L);
    lua_pushcfunction(L, features_index);
    lua_setfield(L, -2, "__index");
    lua_pushcfunction(L, cluster_newindex);
    lua_setfield(L, -2, "__newindex");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    LuaSandbox::set_cached(L, kFeaturesMetaSlot);

    const std::pair<const char*, lua_CFunction> helpers[] = {
        {"presence", l_presence}, {"separation", l_separation}, {"merging", l_merging}};
    for (const auto& [name, fn] : helpers) {
        lua_pushcfunction(L, fn);
        sandbox.set_library_value(name);
    }
}

void push_cluster(lua_State* L, const TrackIndex& index, const core::ClusterTrack& track, int frame) {
    auto* c = static_cast<ClusterUd*>(lua_newuserdatauv(L, sizeof(ClusterUd), 0));
    c->tag = uint32_t(Tag::Cluster);
    c->index = &index;
    c->track = &track;
    c->frame = frame;
    LuaSandbox::push_cached(L, kClusterMetaSlot);
    lua_setmetatable(L, -2);
}

void retarget_cluster(lua_State* L, int stack_index, const core::ClusterTrack& track, int frame) {
    ClusterUd* c = cluster_ud(L, stack_index);
    MSTAMP_CHECK(c != nullptr);
    c->track = &track;
    c->frame = frame;
}

}  // namespace mstamp::stamps::lua
