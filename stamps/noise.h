// Deterministic randomness for shaders: hashed uniform numbers and 3D gradient noise.
#pragma once

#include <cstdint>

namespace mstamp::stamps {

/// A uniform number in [0, 1) that depends only on (seed, key): the same on every machine,
/// thread and run. Shaders call it as rand(cluster.id, k).
double hashed_uniform(int64_t seed, uint64_t key);

/// 3D gradient noise in about [-1, 1], smooth (C2) in every coordinate, zero at integer
/// lattice points; deterministic.
double gradient_noise(double x, double y, double z);

}  // namespace mstamp::stamps
