// SPDX-License-Identifier: GPL-3.0-or-later
// Rounding to a grid can move a corner of a thin triangle across its opposite edge: the
// triangle turns over and the stored surface folds there. Such corners are moved to another
// corner of their grid cell where that turns the triangle back and spoils nothing around.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "grid_moves.h"
#include "vertex_streams.h"

namespace ballmesh::exporters::detail {

// `grid`: bound to the positions of `vs` as rounded to the grid of step `quantum`. Each vertex
// of a turned-over triangle (or of a flat one whose corners are three points in a line) may
// go to another corner of its cell within `reach`, with all its copies, when no triangle around it is then flat or turned over and
// no other vertex sits there. Returns how far the farthest moved vertex now is from its
// position (0 when none moved); the triangles still turned over are left to the caller's
// check.
double unfold_turned_triangles(const VertexStreams& vs, GridVertexMoves& grid, double quantum, double reach);

}  // namespace ballmesh::exporters::detail
