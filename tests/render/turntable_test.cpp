// Turntables: the asset stands on the ground, stays inside and near the centre of every frame
// as the camera circles it, the clip loops, and bad options are errors naming the option.
#include <cmath>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "core/error.h"
#include "render/renderer.h"
#include "render/turntable.h"
#include "stamps/gltf_brush.h"
#include "tests/test_util.h"

namespace mstamp::render {
namespace {

const std::string kBrushes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/brushes/";
const std::string kData = std::string(MSTAMP_SOURCE_DIR) + "/tests/data/";

// Raster position (pixels, y down) of world point `p` seen by `c` on a width × height image,
// computed from the camera's definition (vertical field of view, look-at, up).
glm::vec2 project(const CameraDesc& c, int width, int height, const glm::vec3& p, float* depth) {
    const glm::vec3 f = glm::normalize(c.look_at - c.position);
    const glm::vec3 r = glm::normalize(glm::cross(f, c.up));
    const glm::vec3 u = glm::cross(r, f);
    const glm::vec3 d = p - c.position;
    *depth = glm::dot(d, f);
    const float t = std::tan(0.5f * c.fov_degrees * 3.14159265f / 180.0f);
    const float x = glm::dot(d, r) / (*depth * t * float(width) / float(height));
    const float y = glm::dot(d, u) / (*depth * t);
    return {0.5f * float(width) * (1 + x), 0.5f * float(height) * (1 - y)};
}

// Every corner of the asset's world bounds projects inside the frame, for every frame.
void expect_framed(const Turntable& tt) {
    const TurntableOptions& o = tt.options();
    const core::Bounds& b = tt.bounds();
    for (int f = 0; f < o.frames; ++f) {
        const CameraDesc c = tt.camera(f);
        const glm::mat4 m = tt.stamp(f).transform;
        for (int k = 0; k < 8; ++k) {
            const glm::vec3 corner((k & 1) ? b.max.x : b.min.x, (k & 2) ? b.max.y : b.min.y,
                                   (k & 4) ? b.max.z : b.min.z);
            float depth = 0;
            const glm::vec2 px = project(c, o.width, o.height, glm::vec3(m * glm::vec4(corner, 1)), &depth);
            EXPECT_GT(depth, 0) << "frame " << f;
            EXPECT_GE(px.x, 0) << "frame " << f << " corner " << k;
            EXPECT_LE(px.x, float(o.width)) << "frame " << f << " corner " << k;
            EXPECT_GE(px.y, 0) << "frame " << f << " corner " << k;
            EXPECT_LE(px.y, float(o.height)) << "frame " << f << " corner " << k;
        }
    }
}

TEST(Turntable, AssetStandsOnTheGroundAndStaysInFrameForAnySize) {
    for (const char* name : {"fish.glb", "butterfly.glb", "bird.glb"}) {
        SCOPED_TRACE(name);
        stamps::GltfBrush brush(kBrushes + name);
        TurntableOptions o;
        o.frames = 12;
        o.clip = 0;
        o.width = 64;
        o.height = 36;
        Turntable tt(brush, o);
        // The lowest point over the clip is at world y = 0, centred on the turntable's axis.
        const glm::mat4 m = tt.stamp(0).transform;
        const glm::vec3 lo = glm::vec3(m * glm::vec4(tt.bounds().min, 1));
        const glm::vec3 hi = glm::vec3(m * glm::vec4(tt.bounds().max, 1));
        EXPECT_NEAR(lo.y, 0.0f, 1e-5f);
        EXPECT_NEAR(lo.x + hi.x, 0.0f, 1e-5f);
        EXPECT_NEAR(lo.z + hi.z, 0.0f, 1e-5f);
        expect_framed(tt);
        // The camera circles at one distance from the asset's centre.
        for (int f = 0; f < o.frames; ++f)
            EXPECT_NEAR(glm::length(tt.camera(f).position - tt.camera(f).look_at), tt.camera_distance(), 1e-3f);
    }
    // An asset of another size and shape (the brushes have radius 1), in a tall frame.
    stamps::GltfBrush skin(kData + "SimpleSkin.gltf");
    TurntableOptions o;
    o.frames = 8;
    o.clip = 0;
    o.width = 24;
    o.height = 48;
    Turntable tt(skin, o);
    expect_framed(tt);
}

TEST(Turntable, ClipTimeAdvancesAtTheFrameRateAndLoops) {
    stamps::GltfBrush brush(kBrushes + "butterfly.glb");  // "spawn", 1 s
    TurntableOptions o;
    o.frames = 36;
    o.clip = 0;
    Turntable tt(brush, o);
    EXPECT_DOUBLE_EQ(tt.clip_time(0), 0.0);
    EXPECT_NEAR(tt.clip_time(6), 0.25, 1e-12);
    EXPECT_NEAR(tt.clip_time(23), 23.0 / 24.0, 1e-12);
    EXPECT_NEAR(tt.clip_time(24), 0.0, 1e-12);  // 1 s later: the loop starts again
    EXPECT_NEAR(tt.clip_time(30), 0.25, 1e-12);
    EXPECT_EQ(tt.stamp(30).clip, 0);
    EXPECT_NEAR(tt.stamp(30).clip_time_seconds, 0.25, 1e-12);
    // The spawn clip grows the butterfly from 0.3 of its size: the union covers the full size,
    // the same as the rest pose (which is the clip's end).
    TurntableOptions rest = o;
    rest.clip = -1;
    Turntable still(brush, rest);
    EXPECT_EQ(still.clip_time(30), 0.0);
    EXPECT_EQ(still.stamp(30).clip, -1);
    EXPECT_GE(tt.radius(), 0.99f * still.radius());
    // "takeoff" flies up 2.5 units: the union over the clip holds the whole flight.
    o.clip = brush.clip_index("takeoff");
    Turntable flight(brush, o);
    EXPECT_GT(flight.bounds().max.y - flight.bounds().min.y, 2.0f);
    expect_framed(flight);
}

float at(const std::vector<float>& v, int w, int x, int y) { return v[size_t(y) * size_t(w) + size_t(x)]; }

TEST(Turntable, AssetIsACentredBlobThatTurnsAndTheGroundIsBelow) {
    stamps::GltfBrush brush(kBrushes + "fish.glb");
    TurntableOptions o;
    o.frames = 4;
    o.clip = -1;
    o.width = 32;
    o.height = 24;
    o.samples = 2;
    Turntable tt(brush, o);
    std::vector<std::vector<bool>> masks;
    for (int f = 0; f < o.frames; ++f) {
        SCOPED_TRACE("frame " + std::to_string(f));
        ShotFrameStats stats;
        const Film film = render(*tt.scene(f, &stats));
        EXPECT_EQ(stats.stamps, 1u);
        std::vector<bool> mask(size_t(o.width * o.height));
        double cx = 0, cy = 0;
        int count = 0;
        for (int y = 0; y < o.height; ++y)
            for (int x = 0; x < o.width; ++x) {
                const float id = at(film.stamp_id, o.width, x, y);
                EXPECT_TRUE(id == 0.0f || id == -1.0f) << id;
                if (id != 0.0f) continue;
                mask[size_t(y * o.width + x)] = true;
                cx += x + 0.5;
                cy += y + 0.5;
                ++count;
            }
        ASSERT_GT(count, 0);
        cx /= count;
        cy /= count;
        // Centred within a sixth of the frame, covering a visible but not overwhelming part.
        EXPECT_NEAR(cx, 0.5 * o.width, o.width / 6.0);
        EXPECT_NEAR(cy, 0.5 * o.height, o.height / 6.0);
        const double coverage = double(count) / double(o.width * o.height);
        EXPECT_GT(coverage, 0.02);
        EXPECT_LT(coverage, 0.6);
        // The bottom row is the ground: hit (finite depth), no stamp, lit.
        for (int x = 0; x < o.width; ++x) {
            EXPECT_EQ(at(film.stamp_id, o.width, x, o.height - 1), -1.0f);
            EXPECT_TRUE(std::isfinite(at(film.depth, o.width, x, o.height - 1)));
        }
        double ground = 0;
        for (int x = 0; x < o.width; ++x) ground += double(film.rgba[4 * size_t((o.height - 1) * o.width + x)]);
        EXPECT_GT(ground / o.width, 0.02);
        masks.push_back(mask);
    }
    // Each quarter turn shows the fish from another side (front, side, back, side): the blob
    // changes as the camera turns around an asymmetric asset.
    for (int f = 1; f < o.frames; ++f) {
        int differ = 0;
        for (size_t i = 0; i < masks[0].size(); ++i) differ += masks[size_t(f - 1)][i] != masks[size_t(f)][i];
        EXPECT_GT(differ, 10) << "frames " << f - 1 << " and " << f;
    }
    int side = 0, front = 0;
    for (size_t i = 0; i < masks[0].size(); ++i) {
        front += masks[0][i];
        side += masks[1][i];
    }
    EXPECT_GT(side, front);  // a fish is longer than it is wide
}

TEST(Turntable, FramesAreIdenticalForOneAndTwoThreads) {
    stamps::GltfBrush brush(kBrushes + "butterfly.glb");
    TurntableOptions o;
    o.frames = 8;
    o.clip = 1;
    o.width = 24;
    o.height = 16;
    o.samples = 2;
    Film one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        Turntable tt(brush, o);
        one = render(*tt.scene(3));
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        Turntable tt(brush, o);
        two = render(*tt.scene(3));
    }
    ASSERT_EQ(one.rgba.size(), two.rgba.size());
    EXPECT_EQ(std::memcmp(one.rgba.data(), two.rgba.data(), one.rgba.size() * sizeof(float)), 0);
    EXPECT_EQ(one.stamp_id, two.stamp_id);
}

TEST(Turntable, BadOptionsAreErrorsNamingTheOption) {
    stamps::GltfBrush brush(kBrushes + "bird.glb");
    auto with = [&](auto change) {
        TurntableOptions o;
        change(o);
        return [&brush, o] { Turntable tt(brush, o, "tt"); };
    };
    test::expect_error(with([](TurntableOptions& o) { o.frames = 0; }), {"tt: frames", "got 0"});
    test::expect_error(with([](TurntableOptions& o) { o.width = 0; }), {"tt: resolution", "0x270"});
    test::expect_error(with([](TurntableOptions& o) { o.samples = -1; }), {"tt: samples"});
    test::expect_error(with([](TurntableOptions& o) { o.clip = 2; }), {"tt: clip", "bird.glb", "2 clips"});
    test::expect_error(with([](TurntableOptions& o) { o.fov_degrees = 180; }), {"tt: fov"});
    TurntableOptions o;
    Turntable tt(brush, o, "tt");
    test::expect_error([&] { tt.camera(48); }, {"tt", "frame 48"});
}

}  // namespace
}  // namespace mstamp::render
