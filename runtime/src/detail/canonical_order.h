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

// Reorders in place. triangle_ball[t] < ball_count for every t; vertex_balls has three slots
// per vertex.
void put_in_canonical_order(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                            std::vector<std::uint32_t>& triangle_ball, std::vector<std::uint32_t>& vertex_balls,
                            std::size_t ball_count);

}  // namespace ballmesh::detail
