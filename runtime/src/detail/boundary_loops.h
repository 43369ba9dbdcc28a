// SPDX-License-Identifier: GPL-3.0-or-later
// Chaining arcs into the boundary loops of each ball's exposed region (DESIGN.md §4):
// at a boundary vertex (i, j, k) the loop on ball i switches from circle (i, j) to (i, k).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <ballmesh/context.h>
#include <ballmesh/status.h>

#include "detail/dual_complex.h"

namespace ballmesh::detail {

// The points of each arc, in the arc's own direction (patch i's). For an arc between two
// boundary vertices: start, interior points..., end. For a full circle: its points only.
using ArcPoints = std::vector<std::vector<std::uint32_t>>;

struct BallLoops {
  std::uint32_t ball = kNone;
  std::vector<std::vector<std::uint32_t>> loops;  // vertex ids, exposed region on the left
  std::vector<std::uint32_t> arcs;                // arcs on this ball (indices into complex.arcs)
};

// Groups the arcs by ball and chains them, balls in parallel through `hooks`. Fails with
// Internal when the arcs do not close up into loops (a boundary vertex reached by other
// than one incoming and one outgoing arc).
Status build_boundary_loops(const DualComplex& complex, const ArcPoints& points,
                            const ContextHooks& hooks, std::vector<BallLoops>& out);

// Buffers link_ball_loops works in, reused from one ball to the next.
struct LinkScratch {
  std::vector<std::pair<std::int32_t, std::uint32_t>> outgoing;
  std::vector<std::uint8_t> used;
  std::vector<std::uint32_t> loop;
};

// Chains the loops of one ball again from its arcs (`ball.ball`, `ball.arcs`), after some of
// those arcs were sampled anew.
Status link_ball_loops(const DualComplex& complex, const ArcPoints& points, BallLoops& ball,
                       LinkScratch& scratch);

}  // namespace ballmesh::detail
