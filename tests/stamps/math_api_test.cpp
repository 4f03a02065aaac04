// The shader math API (vec3, quat, helpers, rand, noise) seen from a script.
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "stamps/noise.h"
#include "stamps/stamp_engine.h"
#include "tests/stamps/stamps_test_util.h"

namespace mstamp {
namespace {

std::map<std::string, double> params_of(const std::string& body) {
    const stamps::InMemoryBrushCatalog brushes = test::test_brushes();
    core::Tracks tracks = test::make_tracks(1, 1);
    tracks.clusters.push_back(test::make_track(
        3, 1, 1, 0.1f, [](int) { return glm::vec3(1, 2, 3); }, [](int) { return glm::vec3(0); }));
    const std::string text = "function shade(c, s)\n  s.brush = 'spring'\n" + body + "\nend\n";
    const stamps::StampSet set =
        stamps::evaluate_stamps({stamps::ShaderLayer{"m", {"m.lua", text}, &tracks, &brushes, {}}});
    std::map<std::string, double> out;
    for (const stamps::StampParam& p : set.params_of(set.stamps.at(0))) out[set.name(p.name)] = p.value;
    return out;
}

TEST(MathApi, VectorsAndScalars) {
    auto p = params_of(
        "  local a, b = vec3(1, 2, 3), vec3(4, 5, 6)\n"
        "  local c = cross(vec3(1, 0, 0), vec3(0, 1, 0))\n"
        "  s.params = {d = dot(a, b), md = a:dot(b), cz = c.z, l = length(vec3(3, 4, 0)), ml = vec3(3, 4, 0):length(),\n"
        "    n = normalize(vec3(0, 0, 5)).z, ax = (a + b).x, sy = (b - a).y, mz = (a * 2).z, pz = (2 * a).z,\n"
        "    qz = (a / 2).z, uz = (-a).z, hz = (a * b).z, lv = lerp(a, b, 0.5).y, ln = lerp(2, 4, 0.25),\n"
        "    ss = smoothstep(0, 1, 0.25), cl = clamp(5, 0, 1), rm = remap(5, 0, 10, 100, 200),\n"
        "    eq = (vec3(1, 2, 3) == a) and 1 or 0, dist = distance(a, b), cx = c.x}");
    EXPECT_DOUBLE_EQ(p["d"], 32);
    EXPECT_DOUBLE_EQ(p["md"], 32);
    EXPECT_DOUBLE_EQ(p["cz"], 1);
    EXPECT_DOUBLE_EQ(p["cx"], 0);
    EXPECT_DOUBLE_EQ(p["l"], 5);
    EXPECT_DOUBLE_EQ(p["ml"], 5);
    EXPECT_DOUBLE_EQ(p["n"], 1);
    EXPECT_DOUBLE_EQ(p["ax"], 5);
    EXPECT_DOUBLE_EQ(p["sy"], 3);
    EXPECT_DOUBLE_EQ(p["mz"], 6);
    EXPECT_DOUBLE_EQ(p["pz"], 6);
    EXPECT_DOUBLE_EQ(p["qz"], 1.5);
    EXPECT_DOUBLE_EQ(p["uz"], -3);
    EXPECT_DOUBLE_EQ(p["hz"], 18);
    EXPECT_DOUBLE_EQ(p["lv"], 3.5);
    EXPECT_DOUBLE_EQ(p["ln"], 2.5);
    EXPECT_DOUBLE_EQ(p["ss"], 0.15625);  // 3t² − 2t³ at 0.25
    EXPECT_DOUBLE_EQ(p["cl"], 1);
    EXPECT_DOUBLE_EQ(p["rm"], 150);
    EXPECT_DOUBLE_EQ(p["eq"], 1);
    EXPECT_NEAR(p["dist"], std::sqrt(27.0), 1e-12);
}

TEST(MathApi, Quaternions) {
    auto p = params_of(
        "  local q = quat.axis_angle(vec3(0, 1, 0), math.pi / 2)\n"
        "  local r = q * vec3(1, 0, 0)\n"
        "  local f = quat.from_forward_up(vec3(1, 0, 0), vec3(0, 1, 0))\n"
        "  local fz, fy = f * vec3(0, 0, 1), f:rotate(vec3(0, 1, 0))\n"
        "  local m = slerp(quat.identity(), q, 0.5) * vec3(1, 0, 0)\n"
        "  local back = (q * q:inverse()) * vec3(0, 0, 1)\n"
        "  local t = quat.from_forward_up(vec3(0, 1, 0), vec3(0, 1, 0)) * vec3(0, 0, 1)\n"
        "  s.params = {rx = r.x, rz = r.z, fzx = fz.x, fyy = fy.y, mx = m.x, mz = m.z, bz = back.z, ty = t.y,\n"
        "    qw = quat(2, 0, 0, 0).w}");
    EXPECT_NEAR(p["rx"], 0, 1e-12);
    EXPECT_NEAR(p["rz"], -1, 1e-12);  // right-handed: +X turns to −Z about +Y
    EXPECT_NEAR(p["fzx"], 1, 1e-12);
    EXPECT_NEAR(p["fyy"], 1, 1e-12);
    EXPECT_NEAR(p["mx"], std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(p["mz"], -std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(p["bz"], 1, 1e-12);
    EXPECT_NEAR(p["ty"], 1, 1e-12);  // up parallel to forward still gives a rotation
    EXPECT_DOUBLE_EQ(p["qw"], 1);    // normalised
}

TEST(MathApi, RandAndNoiseAreDeterministic) {
    auto p = params_of(
        "  s.params = {r1 = rand(c.id, 1), r2 = rand(3, 1), r3 = rand(4, 1), r4 = rand(3, 2), rr = rand(3, 1, 10, 20),\n"
        "    n0 = noise(1, 2, 3), nv = noise(vec3(0.3, 0.7, 0.1)), nf = noise(0.3, 0.7, 0.1)}");
    EXPECT_EQ(p["r1"], p["r2"]);
    EXPECT_NE(p["r1"], p["r3"]);
    EXPECT_NE(p["r1"], p["r4"]);
    EXPECT_GE(p["r1"], 0.0);
    EXPECT_LT(p["r1"], 1.0);
    EXPECT_NEAR(p["rr"], 10 + 10 * p["r1"], 1e-12);
    EXPECT_EQ(p["n0"], 0.0);  // gradient noise vanishes on the lattice
    EXPECT_EQ(p["nv"], p["nf"]);
    EXPECT_LE(std::fabs(p["nv"]), 1.0);
}

TEST(MathApi, NoiseIsSmoothAndVaried) {
    // Central differences stay bounded (no jumps), and values spread over the range.
    double lo = 1, hi = -1, max_step = 0;
    for (int i = 0; i < 2000; ++i) {
        const double x = i * 0.01;
        const double a = stamps::gradient_noise(x, 0.37, 1.3), b = stamps::gradient_noise(x + 0.001, 0.37, 1.3);
        lo = std::min(lo, a);
        hi = std::max(hi, a);
        max_step = std::max(max_step, std::fabs(b - a));
    }
    EXPECT_LT(lo, -0.3);
    EXPECT_GT(hi, 0.3);
    EXPECT_LT(max_step, 0.01);
}

}  // namespace
}  // namespace mstamp
