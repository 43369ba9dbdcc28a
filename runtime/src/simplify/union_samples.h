// SPDX-License-Identifier: GPL-3.0-or-later
// Points on the union's boundary, each near a triangle of the mesh it was drawn from: what a
// simplified mesh must stay near.
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/context.h>

#include "detail/ball_grid.h"
#include "detail/geometry.h"

namespace ballmesh::detail {

struct UnionSamples {
  std::vector<Vec3> points;
  std::vector<std::uint32_t> triangle;  // per point, the triangle it was drawn from
};

// The vertices (on the boundary already), then, per triangle, a barycentric grid no coarser
// than `spacing` pushed radially onto the triangle's sphere, kept where no other ball covers
// the point. Deterministic: triangles in order, grid points in order, whatever the threads.
UnionSamples sample_union_near_mesh(const ContextHooks& hooks, const BallGrid& grid, const std::vector<Vec3>& positions,
                                    const std::vector<std::uint32_t>& triangles,
                                    const std::vector<std::uint32_t>& triangle_ball, double spacing);

}  // namespace ballmesh::detail
