// SPDX-License-Identifier: GPL-3.0-or-later
// The patch stage of build_mesh: arc points, loops, and every ball's tessellation.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/context.h>

#include "detail/progress.h"
#include "detail/scratch.h"

namespace ballmesh::detail {

struct PatchStageStats {
  std::uint32_t patches = 0, loops = 0, exposed_balls = 0;
  std::uint32_t resampled_balls = 0;  // balls whose arcs had to be sampled finer
};

// A tile's part in the patch stage (DESIGN.md §8). Balls of the halo's outermost ring are
// not meshed (their neighbours are not all in the tile); every failure of another ball is
// recorded, so that the tiled build can check that each tile saw its halo's balls ask for
// the same finer arcs, in the same rounds, as the tiles owning them did.
struct TileRole {
  const std::vector<std::uint8_t>* ring = nullptr;  // per ball: 0 owned, then its halo ring
  std::uint8_t edge_ring = 3;                        // the outermost ring, not meshed
  const std::vector<std::uint32_t>* ids = nullptr;  // per ball: its index in the whole input
  struct Refine {
    std::uint32_t round, ball, arc;  // the failed ball and an arc it asked to refine
  };
  std::vector<Refine> refines;  // out

  // A request in the whole input's terms: the ball, the round, the arc's balls, then its
  // start's balls and side (kNone for a full circle).
  using Request = std::array<std::uint32_t, 8>;
  // When a tile is run again: the halo balls (rings 1 and 2) then ask for what their owners
  // asked for, in the rounds they asked (and are tessellated in those rounds), instead of
  // what their patches in this tile ask for. Sorted.
  bool impose = false;
  std::vector<Request> imposed;
};

// Fills s.positions (boundary vertices, then arc points, then interior points),
// s.arc_points, s.boundary_balls, s.triangles and s.triangle_ball (grouped by ball, ascending) from
// s.complex. Patches whose chords cross, or whose loops have fewer than three points, get
// their arcs sampled finer and only the balls on those arcs are tessellated again.
Status mesh_patches(Context::Scratch& s, const BuildOptions& options, double tolerance,
                    Progress& progress, PatchStageStats& stats, TileRole* tile = nullptr);

}  // namespace ballmesh::detail
