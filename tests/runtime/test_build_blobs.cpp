// SPDX-License-Identifier: GPL-3.0-or-later
// Random blobs of 1,000 and 10,000 balls: many overlaps, tunnels and voids.
#include <catch2/catch.hpp>

#include <ballmesh/build.h>

#include "configurations.h"
#include "union_checks.h"

using namespace ballmesh;

namespace {
void check_blob(std::size_t n, MeshMode mode, bool self_intersection) {
  const std::vector<double> xyzr = test::random_blob(n, std::uint32_t(n));
  Context context;
  BuildOptions o;
  o.mode = mode;
  Mesh mesh;
  BuildStats stats;
  const Status s = build_mesh(context, BallsView::from_doubles(xyzr.data(), n), o, mesh, &stats);
  INFO(s.message);
  REQUIRE(s.ok());
  INFO(n << " balls: " << stats.topology.components << " components, " << stats.topology.tunnels
         << " tunnels, " << stats.topology.voids << " voids");
  CHECK(stats.topology.tunnels > 0);
  CHECK(stats.topology.voids > 0);
  const double tol = mode == MeshMode::Tolerance ? stats.tolerance_used : 0.0;
  CHECK(test::check_union_mesh(xyzr, mesh, stats, tol, self_intersection, 20000) == "");
}
}  // namespace

TEST_CASE("a random blob of 1,000 balls meshes correctly in tolerance mode", "[runtime][build][blob]") {
  check_blob(1000, MeshMode::Tolerance, true);
}
TEST_CASE("a random blob of 1,000 balls meshes correctly in paper mode", "[runtime][build][blob]") {
  check_blob(1000, MeshMode::Paper, false);
}
TEST_CASE("a random blob of 10,000 balls meshes correctly in tolerance mode", "[runtime][build][blob]") {
  check_blob(10000, MeshMode::Tolerance, true);
}
TEST_CASE("a random blob of 10,000 balls meshes correctly in paper mode", "[runtime][build][blob]") {
  check_blob(10000, MeshMode::Paper, false);
}
