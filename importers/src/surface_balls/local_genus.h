// SPDX-License-Identifier: GPL-3.0-or-later
// Where a shell's extra (or missing) tunnels are: the genus of the mesh cut into grid cells,
// compared cell by cell with the surface's. A whole-shell genus says that a tunnel differs,
// not where, and a round that refines the whole shell refines nowhere in particular.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <ballmesh/mesh.h>

namespace ballmesh::importers::surface {

// A piece of one grid cell's patch whose genus differs from the other mesh's in that cell.
struct GenusCell {
  std::int64_t genus = 0, other_genus = 0;  // this mesh's patch and the other's, in the cell
  std::array<double, 3> lo{}, hi{};         // the box of this mesh's patch in the cell
  std::vector<double> vertices;             // that patch's vertices, 3 doubles each
};

// Cuts `mine` (closed, manifold, oriented: a union's shell given by its triangles) and
// `other` (the surface's shell) into cubes of side `cell` (eight grids shifted by half a cell
// along each axis, so that a handle smaller than half a cell lies whole in a cube of one of
// them) and returns the cubes where the two patches' genera differ, the genus of a patch being
// (2 - V + E - F - boundary loops) / 2 summed over its edge-connected pieces, with a vertex
// where the patch is pinched counted once per fan. A handle larger than half a cell shows in
// no cube. Cubes found by several grids are kept once (the first grid's, by its centre).
std::vector<GenusCell> genus_differences(const Mesh& mine_mesh, const std::vector<std::uint32_t>& mine,
                                         const Mesh& other_mesh, const std::vector<std::uint32_t>& other, double cell);

}  // namespace ballmesh::importers::surface
