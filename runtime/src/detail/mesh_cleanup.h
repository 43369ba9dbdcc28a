// SPDX-License-Identifier: GPL-3.0-or-later
// Degeneracy clean-up (DESIGN.md §6): boundary points that nearly coincide (many spheres
// through one point, tiny arcs) are merged by edge collapses that keep the mesh manifold.
#pragma once

#include <cstdint>
#include <vector>

#include "detail/geometry.h"

namespace ballmesh::detail {

struct CleanupStats {
  std::uint32_t merged_vertices = 0;
  std::uint32_t kept_short_edges = 0;  // short edges whose collapse would break the manifold
};

// Collapses edges shorter than `min_edge`, each only when the link condition holds (the two
// ends share exactly the two neighbours of the edge) and no remaining triangle flips. The
// survivor is the end on more spheres, so vertices stay on the union's boundary. Unused
// vertices are then dropped and the rest renumbered in their original order.
void clean_up_mesh(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                   std::vector<std::uint32_t>& triangle_ball,
                   std::vector<std::uint32_t>& vertex_balls, double min_edge,
                   CleanupStats& stats);

}  // namespace ballmesh::detail
