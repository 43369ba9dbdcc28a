// SPDX-License-Identifier: GPL-3.0-or-later
// Random blobs of balls, shared by the tests and the benchmarks (header only, no deps).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace ballmesh::test {

// n balls, centres uniform in a cube of `side`, radii uniform in [rmin, rmax].
inline std::vector<double> uniform_random_balls(std::size_t n, std::uint64_t seed, double side, double rmin, double rmax) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0, side), rad(rmin, rmax);
  std::vector<double> out;
  out.reserve(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = pos(rng), y = pos(rng), z = pos(rng);
    out.insert(out.end(), {x, y, z, rad(rng)});
  }
  return out;
}

// n balls in a cube whose side grows with n so that the density stays that of 1,000 balls
// in a cube of side 10 (radii 0.5 to 1.5): many overlaps, tunnels and voids.
inline std::vector<double> random_blob(std::size_t n, std::uint64_t seed) {
  return uniform_random_balls(n, seed, 10.0 * std::cbrt(double(n) / 1000.0), 0.5, 1.5);
}

// The loose random union of issue 18: radii uniform in [0.75, 1.25], centres uniform in a
// cube of side 60.6 at 100,000 balls (130.6 at 1M), the same density at any n. Much of each
// sphere is exposed: about 22 triangles per ball at the default tolerance.
inline std::vector<double> loose_blob(std::size_t n, std::uint64_t seed) {
  return uniform_random_balls(n, seed, 60.6 * std::cbrt(double(n) / 100000.0), 0.75, 1.25);
}

}  // namespace ballmesh::test
