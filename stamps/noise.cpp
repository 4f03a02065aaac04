// Hash-based randomness: splitmix64 mixing for rand(), lattice gradients for noise().
#include "stamps/noise.h"

#include <cmath>

namespace mstamp::stamps {

namespace {

uint64_t mix64(uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// One of 12 gradients (the edge midpoints of a cube) for lattice point (i, j, k).
double lattice_gradient_dot(int64_t i, int64_t j, int64_t k, double dx, double dy, double dz) {
    const uint64_t h = mix64(uint64_t(i) * 0x8da6b343ull ^ mix64(uint64_t(j) * 0xd8163841ull ^
                                                               mix64(uint64_t(k) * 0xcb1ab31full)));
    switch (h % 12) {
        case 0: return dx + dy;
        case 1: return -dx + dy;
        case 2: return dx - dy;
        case 3: return -dx - dy;
        case 4: return dx + dz;
        case 5: return -dx + dz;
        case 6: return dx - dz;
        case 7: return -dx - dz;
        case 8: return dy + dz;
        case 9: return -dy + dz;
        case 10: return dy - dz;
        default: return -dy - dz;
    }
}

double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
double mix(double a, double b, double t) { return a + (b - a) * t; }

}  // namespace

double hashed_uniform(int64_t seed, uint64_t key) {
    const uint64_t h = mix64(mix64(uint64_t(seed)) ^ key);
    return double(h >> 11) * (1.0 / 9007199254740992.0);  // 53 bits → [0, 1)
}

double gradient_noise(double x, double y, double z) {
    const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    const int64_t i = int64_t(fx), j = int64_t(fy), k = int64_t(fz);
    const double dx = x - fx, dy = y - fy, dz = z - fz;
    const double u = fade(dx), v = fade(dy), w = fade(dz);
    const double n000 = lattice_gradient_dot(i, j, k, dx, dy, dz);
    const double n100 = lattice_gradient_dot(i + 1, j, k, dx - 1, dy, dz);
    const double n010 = lattice_gradient_dot(i, j + 1, k, dx, dy - 1, dz);
    const double n110 = lattice_gradient_dot(i + 1, j + 1, k, dx - 1, dy - 1, dz);
    const double n001 = lattice_gradient_dot(i, j, k + 1, dx, dy, dz - 1);
    const double n101 = lattice_gradient_dot(i + 1, j, k + 1, dx - 1, dy, dz - 1);
    const double n011 = lattice_gradient_dot(i, j + 1, k + 1, dx, dy - 1, dz - 1);
    const double n111 = lattice_gradient_dot(i + 1, j + 1, k + 1, dx - 1, dy - 1, dz - 1);
    const double nx00 = mix(n000, n100, u), nx10 = mix(n010, n110, u);
    const double nx01 = mix(n001, n101, u), nx11 = mix(n011, n111, u);
    return mix(mix(nx00, nx10, v), mix(nx01, nx11, v), w);
}

}  // namespace mstamp::stamps
