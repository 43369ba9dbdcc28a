// SPDX-License-Identifier: GPL-3.0-or-later
// The tests' own oracle (tests/support/union_checks) fails on planted defects: a patch
// pushed off the union, a patch left out, a vertex moved, and it gives no distance when it
// found nothing to measure.
#include <catch2/catch.hpp>

#include <cmath>

#include <ballmesh/build.h>

#include "union_checks.h"

using namespace ballmesh;

namespace {

struct Union3 {
  std::vector<double> xyzr = {0, 0, 0, 1.0, 1.3, 0, 0, 0.8, 0.6, 1.1, 0, 0.7};
  Mesh mesh;
  BuildStats stats;
  Union3() {
    Context context;
    REQUIRE(build_mesh(context, BallsView::from_doubles(xyzr.data(), 3), {}, mesh, &stats).ok());
  }
};

}  // namespace

TEST_CASE("the union oracle measures a correct mesh within the tolerance and catches planted defects", "[runtime][oracle]") {
  Union3 u;
  const std::vector<test::Sphere> balls = test::spheres_of(u.xyzr);
  const double tau = u.stats.tolerance_used;
  CHECK(test::sampled_mesh_to_union(balls, u.mesh, 4000, 7) <= tau);
  CHECK(test::sampled_union_to_mesh(balls, u.mesh, 4000, 11) <= tau);
  CHECK(test::check_union_mesh(u.xyzr, u.mesh, u.stats, tau, true).empty());

  SECTION("ball 0's patch pushed out by 10 tau") {
    std::vector<std::uint8_t> moved(u.mesh.vertex_count(), 0);
    for (std::size_t t = 0; t < u.mesh.triangle_count(); ++t)
      if (u.mesh.triangle_ball[t] == 0)
        for (int k = 0; k < 3; ++k) moved[u.mesh.triangles[3 * t + k]] = 1;
    for (std::size_t v = 0; v < u.mesh.vertex_count(); ++v)
      if (moved[v])
        for (int k = 0; k < 3; ++k) u.mesh.positions[3 * v + k] *= 1 + 10 * tau;  // ball 0 is at the origin
    CHECK(test::sampled_mesh_to_union(balls, u.mesh, 4000, 7) > 5 * tau);
    CHECK(test::max_vertex_offset(balls, u.mesh) > 5 * tau);
    CHECK_FALSE(test::check_union_mesh(u.xyzr, u.mesh, u.stats, tau, false).empty());
  }
  SECTION("ball 2's patch left out") {
    std::size_t w = 0;
    for (std::size_t t = 0; t < u.mesh.triangle_count(); ++t) {
      if (u.mesh.triangle_ball[t] == 2) continue;
      for (int k = 0; k < 3; ++k) u.mesh.triangles[3 * w + k] = u.mesh.triangles[3 * t + k];
      u.mesh.triangle_ball[w++] = u.mesh.triangle_ball[t];
    }
    u.mesh.triangles.resize(3 * w);
    u.mesh.triangle_ball.resize(w);
    CHECK(test::sampled_union_to_mesh(balls, u.mesh, 4000, 11) > 0.1);
    CHECK_FALSE(test::check_union_mesh(u.xyzr, u.mesh, u.stats, tau, false).empty());
  }
  SECTION("no exposed point to measure is no distance") {
    // One unit ball and a thousand of radius 0.9 inside it: with one sample asked for, its
    // 50 attempts (drawn by area) land on the covered inner spheres only.
    std::vector<test::Sphere> nested = {{0, 0, 0, 1}};
    for (int i = 0; i < 1000; ++i) nested.push_back({0, 0, 0, 0.9});
    CHECK(test::sampled_union_to_mesh(nested, u.mesh, 1, 1) == HUGE_VAL);
  }
}
