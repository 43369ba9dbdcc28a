// SPDX-License-Identifier: GPL-3.0-or-later
// The validator's distance from a point inside the union to its boundary (an upper bound):
// close to the true distance next to an arc, also when a ball has a twin a float rounding
// away, as the colliders of two bones meeting at a joint have.
#include <catch2/catch.hpp>

#include <cmath>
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
