// SPDX-License-Identifier: GPL-3.0-or-later
// The clean-up's collapse of a tiny patch (detail/mesh_cleanup.h), on the neighbourhood of
// the one sliver the 1M-ball blob kept: where four spheres nearly meet, ball S1's whole patch
// is a triangle 2e-4 of its radius across (area 1.1e-8 r^2, under the sliver bound). Its
// corners cannot merge into one vertex directly: an arc point P between two of them has all
// its triangles around the patch, and after the merge two of them lie back to back (a fin).
#include <catch2/catch.hpp>

#include <algorithm>

#include <glm/geometric.hpp>

#include <ballmesh/build.h>

#include "detail/mesh_cleanup.h"
#include "detail/mesh_self_check.h"

using namespace ballmesh;
using detail::Vec3;

TEST_CASE("a tiny patch whose arc point folds into a fin collapses to one closed vertex", "[runtime][cleanup]") {
  // Positions (relative to the build's origin) and radii as the 1M blob's build had them.
  enum : std::uint32_t { A, B, C, P, Q, R, U, Z };
  std::vector<Vec3> positions = {
      {-43.3176154, -0.173612468, 14.3341233}, {-43.317672, -0.173437292, 14.3339927},
      {-43.3177387, -0.173479719, 14.3340822}, {-43.3196085, -0.170867627, 14.3352258},
      {-43.3215967, -0.168132403, 14.3363607}, {-43.4270357, 0.114296059, 14.2828559},
      {-43.3478873, -0.133938327, 14.3492845}};
  // Closed by an apex Z inside the union, below the patch's outward normal.
  const Vec3 outward = glm::normalize(glm::cross(positions[B] - positions[A], positions[C] - positions[A]));
  positions.push_back((positions[Q] + positions[R] + positions[U]) / 3.0 - 0.5 * outward);
  // Balls: S1 (the tiny patch), S2, S3, S4; centres play no part in the clean-up.
  const std::vector<detail::Ball> balls = {{Vec3(0), 1.0785022579351367}, {Vec3(0), 1.3681255404644934},
                                           {Vec3(0), 1.4288161943404556}, {Vec3(0), 1.4032324963286389}};
  std::vector<std::uint32_t> triangles = {A, B, C,  A, C, P,  A, P, B,  B, Q, R,  B, P, Q,
                                          C, B, U,  B, R, U,  C, Q, P,  C, U, Q,
                                          R, Q, Z,  U, R, Z,  Q, U, Z};
  std::vector<std::uint32_t> triangle_ball = {0, 1, 2, 2, 2, 3, 3, 1, 1, 2, 2, 3};
  const std::uint32_t none = Mesh::no_ball;
  std::vector<std::uint32_t> vertex_balls = {0, 1, 2,  0, 2, 3,  0, 1, 3,  1, 2, none,
                                             1, 2, none,  2, 3, none,  1, 3, none,  2, none, none};
  const double diagonal = 175.0;  // the blob's
  detail::MergeScale merge;
  merge.cap = 0.5 * 1e-3 * diagonal;  // half the default tolerance

  // Before: a closed sphere of 8 vertices with a sliver.
  detail::SelfCheckInput in;
  in.positions = &positions;
  in.triangles = &triangles;
  in.triangle_ball = &triangle_ball;
  in.balls = &balls;
  in.topology.components = 1;
  in.diagonal = diagonal;
  const detail::SelfCheckResult before = detail::check_built_mesh(in, ContextHooks{});
  REQUIRE_FALSE(before.ok);
  CHECK(before.message.find("sliver") != std::string::npos);

  detail::CleanupStats stats;
  detail::clean_up_mesh(positions, triangles, triangle_ball, vertex_balls, balls, merge, diagonal, stats);
  const detail::SelfCheckResult after = detail::check_built_mesh(in, ContextHooks{});
  INFO(after.message);
  CHECK(after.ok);
  // The patch, its corners but one and the arc point are gone: the merged vertex, the three
  // far arc points and the apex, each still where it was.
  CHECK(triangles.size() == 3 * 6);
  CHECK(positions.size() == 5);
  CHECK(std::count(triangle_ball.begin(), triangle_ball.end(), 0u) == 0);
  CHECK(positions[0] == Vec3(-43.3176154, -0.173612468, 14.3341233));
}

TEST_CASE("a tiny void whose shell comes out flat is filled whatever its volume's sign", "[runtime][cleanup]") {
  // Polar balls of the noisy fandisk (8k samples): where four polar balls nearly meet at a
  // point, a void 2.7e-9 across whose four corners are flat to 1e-8 of that width. Its four
  // triangles are slivers and its signed volume, +7e-35, is rounding noise: it was taken for
  // an outer shell and kept, and the build's check failed on the sliver.
  enum : std::uint32_t { A, B, C, D };
  std::vector<Vec3> positions = {{-1.633515478848133, -0.55535866363883246, -1.3886890417495725},
                                 {-1.6335154789497393, -0.55535866349215823, -1.3886890417757172},
                                 {-1.6335154784086903, -0.55535866528810729, -1.3886890426087157},
                                 {-1.6335154794704201, -0.5553586629339875, -1.3886890420950211}};
  std::vector<std::uint32_t> triangles = {A, B, C, C, B, D, C, D, A, D, B, A};
  std::vector<std::uint32_t> triangle_ball = {0, 0, 1, 2};
  const std::vector<detail::Ball> balls = {
      {Vec3(0), 0.065081440652053749}, {Vec3(0), 0.057487297872724302}, {Vec3(0), 0.3380542849112162}};
  const std::uint32_t none = Mesh::no_ball;
  std::vector<std::uint32_t> vertex_balls = {0, 1, 2, 0, 2, none, 0, 1, none, 1, 2, none};
  const double diagonal = 10.0;  // of the fandisk's balls' order: the sliver bound is the radius's
  double volume = 0;
  for (std::size_t t = 0; t < 4; ++t) {
    const Vec3 a = positions[triangles[3 * t]] - positions[A], b = positions[triangles[3 * t + 1]] - positions[A],
               c = positions[triangles[3 * t + 2]] - positions[A];
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  REQUIRE(volume >= 0);  // the case: it looks like an outer shell
  const std::uint32_t filled = detail::fill_tiny_voids(positions, triangles, triangle_ball, vertex_balls, balls,
                                                       detail::void_fill_scale(0.5e-3 * diagonal), diagonal);
  CHECK(filled == 1);
  CHECK(triangles.empty());
  CHECK(positions.empty());
}

TEST_CASE("a void wider than half the tolerance is never filled, whichever way it faces", "[runtime][cleanup]") {
  // An octahedron 3.5 across, its triangles slivers for a ball of r = 1e6, at half the
  // tolerance 0.5: the fill width is min(1e-2 r, 0.5) = 0.5 and nothing is filled. The floor
  // of the distance (1e-5 r = 10) passed the cap before, and the void facing inwards was
  // filled: the surface moved by 3.5, seven times half the tolerance.
  std::vector<Vec3> positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<std::uint32_t> triangles = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  std::vector<std::uint32_t> triangle_ball(8, 0);
  const std::vector<detail::Ball> balls = {{Vec3(0), 1e6}};
  const std::uint32_t none = Mesh::no_ball;
  std::vector<std::uint32_t> vertex_balls(18, none);
  const double diagonal = 1e9;
  for (const bool inward : {false, true}) {
    std::vector<std::uint32_t> t = triangles;
    if (inward)
      for (std::size_t k = 0; k < t.size(); k += 3) std::swap(t[k + 1], t[k + 2]);
    std::vector<Vec3> p = positions;
    std::vector<std::uint32_t> tb = triangle_ball, vb = vertex_balls;
    CHECK(detail::fill_tiny_voids(p, t, tb, vb, balls, detail::void_fill_scale(0.5), diagonal) == 0);
    CHECK(t.size() == 24);
  }
}
