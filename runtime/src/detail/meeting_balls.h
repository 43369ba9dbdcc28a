// SPDX-License-Identifier: GPL-3.0-or-later
// Which balls meet which: the neighbourhoods a tile's halo is made of (DESIGN.md §8).
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/context.h>

#include "detail/geometry.h"

namespace ballmesh::detail {

// Ball i's neighbours are neighbours[offsets[i] .. offsets[i + 1]), ascending: every ball j
// whose centre is closer than r_i + r_j (and, by a margin of 1e-9 of that sum, a few that
// only touch: a halo may hold more balls than it needs, never fewer).
struct MeetingBalls {
  std::vector<std::uint64_t> offsets;
  std::vector<std::uint32_t> neighbours;
};

// A hash grid of levels whose cells grow fourfold, each ball in the level whose cells are
// at least its diameter: a ball then looks at no more than 27 cells of each level at or
// above its own, whatever the spread of radii. Blocks of balls run through `hooks`'
// parallel_for; the result does not depend on it.
void find_meeting_balls(const std::vector<Ball>& balls, const ContextHooks& hooks, MeetingBalls& out);

}  // namespace ballmesh::detail
