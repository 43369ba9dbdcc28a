// SPDX-License-Identifier: GPL-3.0-or-later
// The validator's union -> mesh side, ball by ball (DESIGN.md §8: whether and where a sphere
// is exposed is decided by the balls meeting it). Random samples over the whole union miss
// a single exposed ball among a hundred thousand; here every ball is probed, so a ball left
// out of the mesh is found whatever the input's size. Private to runtime/src/embree/.
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <vector>

#include "detail/geometry.h"
#include "detail/progress.h"

namespace ballmesh::detail::embree {

struct CoverageRequest {
  const std::vector<Ball>* balls = nullptr;             // the union, in the working frame
  const std::vector<Vec3>* boundary_points = nullptr;   // where three spheres meet, exposed
  const std::vector<std::uint32_t>* boundary_ball = nullptr;  // a ball of each such point
  RTCScene mesh = nullptr;
  const std::vector<Vec3>* positions = nullptr;         // the mesh, in the working frame
  const std::vector<std::uint32_t>* triangles = nullptr;
  std::uint64_t seed = 1;
  std::uint32_t probes_per_ball = 32;
  std::uint32_t shared_samples = 20000;                 // shared out by exposed area
  // Exposed points within `excluded_radius` of one of these are not counted when they are
  // farther than 2·excluded_radius from the mesh (the boundary of voids build_mesh fills).
  const std::vector<Vec3>* excluded_points = nullptr;
  double excluded_radius = 0;
};

struct CoverageResult {
  double max_distance = 0;            // farthest exposed point from the mesh
  std::uint32_t worst_ball = kNone;   // the ball it lies on
  std::uint64_t exposed_balls = 0;    // balls with an exposed probe
  std::uint64_t boundary_points = 0;  // boundary points checked
};

// Measures how far the exposed points of every ball, and the given boundary points, are from
// the mesh. Copies (balls equal to an earlier one) count as one ball. Deterministic: the same
// request gives the same result whatever the thread count. False when cancelled.
bool measure_exposed_coverage(const CoverageRequest& request, Progress& progress,
                              CoverageResult& result);

}  // namespace ballmesh::detail::embree
