// SPDX-License-Identifier: GPL-3.0-or-later
// After rounding to the grid, vertices are pushed outwards where the rounding allows it. The
// mesh's largest deviations from the union are its triangles' sags below the spheres: a
// vertex rounded inwards deepens the sag of every triangle around it, one rounded outwards
// makes it shallower. Each vertex may go to the corner of its grid cell farthest along the
// surface's outward normal among those within half a cell diagonal (√3/2 of a step, the bound
// of rounding to the nearest point), so the position bound stays what it was.
#pragma once

#include <cstddef>

#include "grid_moves.h"

namespace ballmesh::exporters::detail {

// `grid`: bound to the positions as rounded to the grid. A vertex moves, with all its copies, only when it shares its point with no
// other vertex, every triangle around it is proper before and after (not flat, not turned
// over) and the target point is free, so the stored mesh keeps what the checks found. The
// outward normal of a mesh vertex is the sum of its triangles' area vectors (across an arc,
// the bisector of the spheres). Returns how many mesh vertices moved.
std::size_t push_outwards(GridVertexMoves& grid);

}  // namespace ballmesh::exporters::detail
