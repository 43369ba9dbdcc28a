// SPDX-License-Identifier: GPL-3.0-or-later
// The validator's random numbers: each block of samples of each stage draws from its own
// generator, seeded from (seed, stage, block) alone, so a report does not depend on how the
// work was split between threads. Private to runtime/src/embree/.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "detail/geometry.h"

namespace ballmesh::detail::embree {

// The random numbers of one block of one stage, from (seed, stage, block) alone.
class Sampler {
 public:
  Sampler(std::uint64_t seed, std::uint64_t stage, std::uint64_t block, const Vec3& lo, const Vec3& hi)
      : rng_(mix(mix(mix(seed) ^ stage) ^ block)), lo_(lo), hi_(hi) {}
  double uniform() { return u01_(rng_); }
  Vec3 in_box() {
    const double x = uniform(), y = uniform(), z = uniform();
    return Vec3(lo_.x + x * (hi_.x - lo_.x), lo_.y + y * (hi_.y - lo_.y), lo_.z + z * (hi_.z - lo_.z));
  }
  Vec3 direction() {
    for (;;) {
      const double x = gauss_(rng_), y = gauss_(rng_), z = gauss_(rng_);
      const Vec3 d(x, y, z);
      const double l = glm::length(d);
      if (l > 1e-9) return d / l;
    }
  }

 private:
  // SplitMix64's finaliser: neighbouring (stage, block) pairs get unrelated seeds.
  static std::uint64_t mix(std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u01_{0, 1};
  std::normal_distribution<double> gauss_{0, 1};
  Vec3 lo_, hi_;
};

}  // namespace ballmesh::detail::embree
