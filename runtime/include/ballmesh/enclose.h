// SPDX-License-Identifier: GPL-3.0-or-later
// Enclosing proxies: a closed mesh that contains every ball, for collision and occlusion uses
// where the proxy must not cut into the shape.
//
// The mesh of the balls grown by a margin m, built at tolerance τ < m, lies inside the grown
// union and within τ of its boundary; growing every radius by m is the union's Minkowski sum
// with a ball of radius m, so each mesh point is outside the union by at least m − τ and at
// most m, and the union (at depth m in the grown one) is inside the mesh.
#pragma once

#include <cstdint>
#include <string>

#include <ballmesh/balls.h>
#include <ballmesh/context.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh {

// `balls` with every radius grown by `margin` (> 0, finite), in `out`.
[[nodiscard]] Status grow_balls(const BallsView& balls, double margin, Balls& out) noexcept;

struct EnclosureOptions {
  // Most a mesh point may lie outside the union (the margin the balls were grown by, plus
  // what an encoding added). [Limit: > 0]
  double max_gap = 0;
  // Points drawn on the spheres, shared out among the balls by their sphere's area; those in
  // no other ball (on the union's boundary) are tested to lie inside the mesh. [Default: 20000]
  std::uint32_t union_samples = 20000;
  std::uint64_t seed = 1;
};

struct EnclosureReport {
  // Over the mesh's vertices, edge midpoints and triangle centroids: the least and the most
  // distance outside the union (exact: min over balls of |p - c| - r; negative: inside).
  double gap_min = 0, gap_max = 0;
  std::uint64_t mesh_points = 0, mesh_points_inside = 0;  // checked, and those inside the union
  // Points on the union's boundary (on a sphere, in no other ball) and those the mesh does not
  // contain (odd crossings along three random rays, by majority).
  std::uint64_t union_points = 0, union_points_outside = 0;
  bool passed = false;
  std::string failures;  // why not; empty when passed
};

// Checks that `mesh` encloses the union of `balls`: no mesh point checked inside the union
// or farther than max_gap outside it, and no union point outside the mesh.
[[nodiscard]] Status check_enclosure(Context& context, const BallsView& balls, const Mesh& mesh,
                                     const EnclosureOptions& options, EnclosureReport& report) noexcept;

}  // namespace ballmesh
