// SPDX-License-Identifier: GPL-3.0-or-later
// What the two joins of an out-of-core tiled build share (out_of_core.cpp, join_stream.cpp).
#pragma once

#include <string>
#include <vector>

#include <ballmesh/tiles.h>

#include "detail/mesh_union.h"
#include "detail/progress.h"
#include "tiles/tile_files.h"

namespace ballmesh::detail {

// Reads every tile's output into `parts` (with `skip_mesh`, without its mesh arrays, whose
// places go to `arrays`), fails naming the tiles not built, and runs again, writing back, each
// tile whose halo saw other requests for finer arcs than their owners (DESIGN.md §8), until
// all agree or kMaxTilePasses have passed. `report` gets the missing tiles and the reruns.
Status settle_tiles(const std::string& directory, const PlanHeader& header, const std::vector<PlanTile>& index,
                    Progress& progress, bool skip_mesh, std::vector<TileOutput>& parts,
                    std::vector<TileMeshArrays>& arrays, TileJoinReport& report);

// What plan_tiles and plan_tiles_streaming tell of the plan they wrote, and the header they
// write: the build options and frame every tile and the join read back.
void fill_info(const PlanHeader& header, const std::vector<PlanTile>& index, TilePlanInfo& info);
PlanHeader plan_header(const BuildOptions& options, std::uint32_t tiles, std::uint64_t balls,
                       const UnionMeshing& meshing, const Vec3& origin);

// Creates the plan's folder if missing and removes the tile outputs of a plan before.
Status prepare_plan_folder(const std::string& directory);

}  // namespace ballmesh::detail
