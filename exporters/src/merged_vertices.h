// SPDX-License-Identifier: GPL-3.0-or-later
// Vertices of the mesh closer than a grid step can round to one grid point; the triangles
// between them go flat and the stored surface is no longer a manifold there. Rather than make
// the whole grid finer (a bit per coordinate for every vertex) for a few short edges, one of
// the vertices moves to a free grid point near its position where every triangle around it is
// proper again.
#pragma once

#include "grid_moves.h"

namespace ballmesh::exporters::detail {

// `grid`: bound to the positions as rounded to the grid of step `quantum`. A mesh vertex that shares its point with another goes, with all its copies,
// to the nearest grid point within `reach` of its position (and at most four steps) that is
// free and leaves none of its triangles flat or turned over, or, failing that, to one that
// leaves fewer of them so; a few vertices all on one point with their triangles among
// themselves (a void smaller than a step) move together. Vertices that find no such point stay
// (the caller's check sees them). Returns how far the farthest moved vertex now is from its
// position (0 when none moved).
double separate_merged_vertices(GridVertexMoves& grid, double quantum, double reach);

}  // namespace ballmesh::exporters::detail
