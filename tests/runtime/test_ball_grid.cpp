// SPDX-License-Identifier: GPL-3.0-or-later
// The validator's distance from a point inside the union to its boundary (an upper bound):
// close to the true distance next to an arc, also when a ball has a twin a float rounding
// away, as the colliders of two bones meeting at a joint have.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "detail/ball_grid.h"

using namespace ballmesh::detail;

TEST_CASE("inside a chain of balls next to an arc, the inside distance bound is the distance to the arc") {
  for (const double twin : {0.0, 1.2e-8}) {
    // Two balls of radius 0.08, 0.04 apart along y; with `twin`, a copy of the second that much
    // nearer the first: it covers the first two's arc by about 1e-8.
    std::vector<Ball> balls = {{Vec3(0, 0, 0), 0.08}, {Vec3(0, 0.04, 0), 0.08}};
    if (twin > 0) balls.push_back({Vec3(0, 0.04 - twin, 0), 0.08});
    const BallGrid grid(balls);
    // The arc is the circle y = 0.02, radius sqrt(0.08² - 0.02²); p lies 0.002 inside it, on
    // the second ball's side, its triangle's normal leaning along the chain.
    const double rho = std::sqrt(0.08 * 0.08 - 0.02 * 0.02);
    const Vec3 p(rho - 0.002, 0.0201, 0);
    const Vec3 leaning = glm::normalize(Vec3(0.3, 1, 0));
    const double bound = grid.inside_distance_bound(p, leaning, 1);
    const double truth = glm::length(p - Vec3(rho, 0.02, 0));  // the arc's nearest point
    INFO("twin " << twin << ": bound " << bound << ", distance " << truth);
    CHECK(bound >= truth - 1e-9);
    CHECK(bound <= truth + 1e-6);
  }
}

TEST_CASE("the inside distance is the distance to the nearest exposed sphere point, whatever the normal") {
  // Random overlapping balls; points inside the union, each with a normal drawn at random
  // (a simplified mesh's triangles span several spheres, so their normals may point along
  // the union's inside). The truth is approached from above by dense points on the spheres
  // that no other ball covers: the bound may not be above their nearest (it is exact), nor
  // below it by more than their spacing (it bounds the distance from above).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Ball> balls;
  for (int i = 0; i < 12; ++i) balls.push_back({Vec3(2 * u(rng), 2 * u(rng), 2 * u(rng)), 0.5 + 0.5 * u(rng)});
  const BallGrid grid(balls);
  // Exposed sphere points on a Fibonacci lattice per sphere, spacing about `spacing`.
  const double spacing = 0.004;
  std::vector<Vec3> exposed;
  for (std::uint32_t i = 0; i < balls.size(); ++i) {
    const double r = balls[i].r;
    const int n = int(4 * M_PI * r * r / (spacing * spacing));
    for (int k = 0; k < n; ++k) {
      const double z = 1 - 2 * (k + 0.5) / n, rho = std::sqrt(1 - z * z), phi = k * M_PI * (3 - std::sqrt(5.0));
      const Vec3 q = balls[i].c + r * Vec3(rho * std::cos(phi), rho * std::sin(phi), z);
      if (!grid.covered_except(q, i, i)) exposed.push_back(q);
    }
  }
  REQUIRE(exposed.size() > 1000);
  int inside = 0;
  double worst_above = 0, worst_below = 0;
  while (inside < 200) {
    const Vec3 p(2 * u(rng), 2 * u(rng), 2 * u(rng));
    if (grid.signed_distance(p) >= -0.01) continue;  // inside, not on the boundary
    ++inside;
    const Vec3 normal = glm::normalize(Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
    double nearest = HUGE_VAL;
    for (const Vec3& q : exposed) nearest = std::min(nearest, glm::length(p - q));
    const double bound = grid.inside_distance_bound(p, normal, 0);
    worst_above = std::max(worst_above, bound - nearest);
    worst_below = std::max(worst_below, nearest - bound);
    // The capped form agrees below its cap and says "farther" above it.
    const double capped = grid.inside_distance_below(p, HUGE_VAL, 0.5 * nearest + 0.5 * bound + 0.05);
    if (bound < 0.5 * nearest + 0.5 * bound + 0.05) CHECK(std::fabs(capped - bound) <= 1e-12);
  }
  INFO("bound above the sampled nearest by up to " << worst_above << ", below it by up to " << worst_below);
  CHECK(worst_above <= 1e-9);
  CHECK(worst_below <= spacing);
}
