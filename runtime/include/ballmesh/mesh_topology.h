// SPDX-License-Identifier: GPL-3.0-or-later
// Combinatorial checks of a triangle mesh: closedness, manifoldness, orientation, shells.
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh {

struct MeshTopologyReport {
  std::uint64_t vertices = 0;
  std::uint64_t triangles = 0;
  std::uint64_t boundary_edges = 0;        // edges used by one triangle (0 when closed)
  std::uint64_t nonmanifold_edges = 0;     // edges used by more than two triangles
  std::uint64_t misoriented_edges = 0;     // edges whose two triangles run the same way
  std::uint64_t nonmanifold_vertices = 0;  // vertices whose triangle fan is not one disk
  std::uint64_t degenerate_triangles = 0;  // a repeated vertex index
  std::uint64_t unused_vertices = 0;
  std::uint32_t shells = 0;                // connected components of triangles
  std::int64_t euler_characteristic = 0;   // V - E + F over used vertices
  std::uint32_t total_genus = 0;           // sum over shells of (2 - chi) / 2, when closed
  std::vector<double> shell_volumes;       // signed volume per shell, in shell order
  std::vector<std::int64_t> shell_euler;   // Euler characteristic per shell
  std::vector<std::uint32_t> triangle_shell;  // per triangle, its shell (UINT32_MAX: degenerate)

  bool closed_manifold() const noexcept {
    return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0 &&
           nonmanifold_vertices == 0 && degenerate_triangles == 0;
  }
};

// Analyses `mesh`. Never fails; indices out of range count as degenerate triangles.
MeshTopologyReport analyze_mesh_topology(const Mesh& mesh) noexcept;

// Pairs of triangles that intersect other than at the edge or vertex they share (CGAL's
// Polygon_mesh_processing::self_intersections, exact predicates): 0 for a mesh that does not
// cut through itself. Counting stops at `limit`. A mesh that is not a closed, oriented
// manifold is InvalidArgument (ask analyze_mesh_topology first).
[[nodiscard]] Status count_self_intersections(const Mesh& mesh, std::uint64_t& pairs,
                                              std::uint64_t limit = 1'000'000) noexcept;

// Signed volume of the whole mesh (sum over triangles of the tetrahedra to the origin).
double mesh_signed_volume(const Mesh& mesh) noexcept;

}  // namespace ballmesh
