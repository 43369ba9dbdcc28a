// SPDX-License-Identifier: GPL-3.0-or-later
// A build split into tiles (DESIGN.md §8): each tile meshes the balls it owns, with a halo;
// the owned triangles are joined into the untiled build's mesh.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <ballmesh/build.h>

#include "detail/mesh_self_check.h"
#include "detail/mesh_union.h"
#include "tiles/tile_run.h"

namespace ballmesh::detail {

// Meshes `balls` (working frame, contact rule applied) in the tiles `owner` gives each ball
// (split_into_tiles of the balls before the contact rule). On success,
// `equal` says whether the joined mesh is the untiled build's: false (with `why` saying
// which tile saw what) when a tile's halo was too shallow for the resampling it met, or a
// tile failed; the caller then builds untiled. A non-success status (cancelled, out of
// memory) ends the build. The tiles work in scratch from `pool` (emptied before returning).
Status build_tiled(const std::vector<Ball>& balls, const std::vector<std::uint32_t>& owner, const UnionMeshing& meshing,
                   std::uint32_t tiles, TileScratchPool& pool, Progress& progress, TiledMesh& out, bool& equal, std::string& why);

// The untiled build's limit on the joined mesh: its triangles above `max_triangles` give the
// untiled build's error. (The untiled build counts as it goes, before the clean-up removes
// a few, so within that margin of the limit it may refuse a mesh the tiles return.)
Status check_triangle_limit(std::uint64_t triangles, std::uint64_t max_triangles);

// Checks the joined mesh of `balls` (working frame) as build_mesh checks its own and, when it
// passes, moves it into `out` (back in the input's frame, by `origin`) and its figures into
// `stats`, which comes in with the frame's (balls, diagonal, tolerance_used). When it fails,
// returns false with `why`.
bool finish_tiled_mesh(TiledMesh& tiled, const std::vector<Ball>& balls, double diagonal, const Vec3& origin,
                       std::uint32_t tiles, SelfCheckScratch* scratch, const ContextHooks& hooks, Mesh& out,
                       BuildStats& stats, std::string& why);

}  // namespace ballmesh::detail
