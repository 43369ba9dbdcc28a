// SPDX-License-Identifier: GPL-3.0-or-later
// The shells of a closed triangle mesh (its connected components), with their orientation
// and genus: the surface's Betti numbers, and where the union's shells differ from them.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/mesh.h>

namespace ballmesh::importers::surface {

struct Shell {
  std::vector<std::uint32_t> triangles;  // in index order
  double volume = 0;                     // signed: > 0 outward (a component), < 0 inward (a void)
  std::int64_t euler = 0;
  std::int64_t genus() const noexcept { return (2 - euler) / 2; }
  std::array<double, 3> lo{}, hi{};      // bounding box of its vertices
};

struct Shells {
  std::vector<Shell> shells;                // ordered by their lowest triangle
  std::vector<std::uint32_t> shell_of_triangle;
};

// Triangles joined through shared vertices (a closed manifold's shells).
Shells find_shells(const Mesh& mesh);

// A closed, oriented mesh's Betti numbers as a solid: outward shells, total genus, inward
// shells.
Topology solid_topology(const Shells& shells);

}  // namespace ballmesh::importers::surface
