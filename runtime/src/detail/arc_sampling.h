// SPDX-License-Identifier: GPL-3.0-or-later
// Placing points along the exposed circle arcs (DESIGN.md §3, §5).
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/build.h>

#include "detail/dual_complex.h"

namespace ballmesh::detail {

// An arc as angles on its circle: the point at angle φ is centre + radius·(cos φ·e1 +
// sin φ·e2); angles grow positively about `axis` (c_i - c_j), from 0 at the arc's start
// to `sweep` at its end (2π for a full circle).
struct ArcGeometry {
  Vec3 centre, axis, e1, e2;
  double radius = 0;
  double sweep = 0;
};

// `vertex_points[v]` is where boundary vertex v lies: the complex's vertex_points, or the
// patch stage's positions, which start with them.
ArcGeometry arc_geometry(const std::vector<Ball>& balls, const std::vector<Vec3>& vertex_points,
                         const CircleArc& arc);

// Chord segments an arc needs: every chord within `tolerance` of the circle in tolerance
// mode; in paper mode one chord per arc unless it turns more than 120° (full circles: 3).
std::uint32_t arc_segments(const ArcGeometry& g, MeshMode mode, double tolerance);

// The point at fraction t in [0, 1] along the arc.
Vec3 arc_point(const ArcGeometry& g, double t);

}  // namespace ballmesh::detail
