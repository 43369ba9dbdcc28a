// SPDX-License-Identifier: GPL-3.0-or-later
// A build split into tiles (DESIGN.md §8): each tile meshes the balls it owns, with a halo;
// the owned triangles are joined into the untiled build's mesh.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <ballmesh/build.h>

#include "detail/mesh_union.h"

namespace ballmesh::detail {

struct TiledMesh {
  std::vector<Vec3> positions;  // working frame
  std::vector<std::uint32_t> triangles, triangle_ball, vertex_balls;
  std::uint32_t components = 0;  // b0 of the whole complex
  std::int64_t euler = 0;        // χ of the whole complex
  BuildStats stats;              // the counts of the meshing stages, over owned parts
};

// Meshes `balls` (working frame, contact rule applied) in `tiles` tiles. On success,
// `equal` says whether the joined mesh is the untiled build's: false (with `why` saying
// which tile saw what) when a tile's halo was too shallow for the resampling it met, or a
// tile failed; the caller then builds untiled. A non-success status (cancelled, out of
// memory) ends the build.
Status build_tiled(const std::vector<Ball>& balls, const UnionMeshing& meshing, std::uint32_t tiles,
                   Progress& progress, TiledMesh& out, bool& equal, std::string& why);

}  // namespace ballmesh::detail
