// SPDX-License-Identifier: GPL-3.0-or-later
// Degeneracy clean-up (DESIGN.md §6): boundary points that nearly coincide (many spheres
// through one point, tiny arcs) are merged by edge collapses that keep the mesh manifold.
#pragma once

#include <cstdint>
#include <vector>

#include "detail/dual_complex.h"
#include "detail/geometry.h"

namespace ballmesh::detail {

// Before tessellation: an arc whose ends are closer than `relative_distance` times the
// smaller radius of its two balls (four or more
// spheres through one point, as in grids of equal balls and unions of polar balls) is
// collapsed: its two boundary vertices become one and the arc is dropped, unless every arc
// of its connected piece of the boundary is that short (a tiny void or bubble, which would
// vanish: it is kept as it is). Returns the
// number of vertices merged away; they stay in `complex.vertices` but no arc uses them.
std::uint32_t collapse_short_arcs(DualComplex& complex, const std::vector<Ball>& balls,
                                  double relative_distance);

struct CleanupStats {
  std::uint32_t merged_vertices = 0;
  std::uint32_t kept_short_edges = 0;  // short edges whose collapse would break the manifold
};

// Collapses edges shorter than `relative_edge` times the radius of their triangle's ball,
// each only when the link condition holds (the two
// ends share exactly the two neighbours of the edge) and no remaining triangle flips. The
// survivor is the end on more spheres, so vertices stay on the union's boundary. Unused
// vertices are then dropped and the rest renumbered in their original order.
void clean_up_mesh(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                   std::vector<std::uint32_t>& triangle_ball,
                   std::vector<std::uint32_t>& vertex_balls, const std::vector<Ball>& balls,
                   double relative_edge, CleanupStats& stats);

}  // namespace ballmesh::detail
