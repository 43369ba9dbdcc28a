// SPDX-License-Identifier: GPL-3.0-or-later
// The meshing stages of build_mesh, from the balls in their working frame to the cleaned-up
// mesh: dual complex, patches, isolated spheres, clean-up, tiny voids. build_mesh runs them
// on the whole input; a tiled build runs them on each tile (DESIGN.md §8).
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/mesh.h>

#include "detail/mesh_cleanup.h"
#include "detail/patch_stage.h"
#include "detail/progress.h"
#include "detail/scratch.h"

namespace ballmesh::detail {

struct KeptTriangulation;  // remesh/kept_triangulation.h

struct UnionMeshing {
  const BuildOptions* options = nullptr;
  double tolerance = 0;  // absolute; 0 in paper mode
  MergeScale merge;
  double diagonal = 0;  // of the whole input's box
  // A tile: its owned balls and its rings (TileRole). Isolated spheres and the check that
  // every exposed ball has triangles are then for owned balls only, and open shells are
  // never filled as voids.
  const std::vector<std::uint8_t>* owned = nullptr;
  TileRole* tile = nullptr;
  std::vector<std::uint32_t>* filled_lowest_balls = nullptr;  // out: each filled void's lowest ball
  // Whether s.complex is still wanted after mesh_union (a tile reads its arcs and simplices);
  // otherwise it is freed before the clean-up, whose peak it would be part of.
  bool keep_complex = false;
  // The regular triangulation kept between builds of moving balls (the Remesher's), or null.
  KeptTriangulation* kept = nullptr;
};

// The absolute tolerance and merge scale of `options` for a union whose box has this
// diagonal, into `out` (options, tolerance, merge and diagonal; the tile fields untouched).
Status meshing_parameters(const BuildOptions& options, double diagonal, UnionMeshing& out);

// A mesh in the working frame moved back to the input's (by `origin`) into a Mesh. The index
// arrays are swapped into `out`, not copied (at 14M triangles a copy was 230 MB on top of the
// build's peak): `triangles`, `triangle_ball` and `vertex_balls` get out's old buffers, so a
// reused Mesh and a reused context keep their capacity between builds.
void write_output_mesh(const std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                       std::vector<std::uint32_t>& triangle_ball, std::vector<std::uint32_t>& vertex_balls,
                       const Vec3& origin, Mesh& out);

// Meshes s.balls (working frame, contact rule applied) into s.positions, s.triangles,
// s.triangle_ball and `vertex_balls` (three slots per vertex, Mesh::no_ball when unused),
// filling the stats of those stages (not the frame's, the check's or the totals). The patch
// stage's inputs (s.arc_points, and s.complex unless in.keep_complex) are freed once the
// patches are made: the complex's topology is in stats.topology.
Status mesh_union(Context::Scratch& s, const UnionMeshing& in, Progress& progress, BuildStats& stats,
                  std::vector<std::uint32_t>& vertex_balls);

}  // namespace ballmesh::detail
