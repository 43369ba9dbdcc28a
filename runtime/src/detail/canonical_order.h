// SPDX-License-Identifier: GPL-3.0-or-later
// The order build_mesh returns a mesh in: triangles grouped by ball, balls ascending, each
// ball's in the order its patch made them; vertices numbered by first use. It depends only
// on each ball's triangles, so a tiled build, which meshes each ball in the one tile owning
// it, returns the same arrays as the untiled build (DESIGN.md §8).
#pragma once

#include <cstdint>
#include <vector>

#include "detail/geometry.h"

namespace ballmesh::detail {

// Reorders each ball's triangles together, balls ascending, each ball's kept in their order:
// a stable sort by ball. The array must be in that order but for a tail (the patches redone
// after resampling, the whole spheres of isolated balls), which is sorted apart and merged in
// from the back, in place: a copy of the whole array was the loose 1M union's peak (16 bytes
// a triangle, 217 MiB).
void group_triangles_by_ball(std::vector<std::uint32_t>& triangles, std::vector<std::uint32_t>& triangle_ball);

// Reorders in place (vertex_balls has three slots per vertex).
void put_in_canonical_order(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                            std::vector<std::uint32_t>& triangle_ball, std::vector<std::uint32_t>& vertex_balls);

}  // namespace ballmesh::detail
