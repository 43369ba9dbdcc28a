// SPDX-License-Identifier: GPL-3.0-or-later
// Simplification against the union: fewer triangles for a far level of detail, each edge
// collapse kept only while the mesh stays within a bound of the union itself (not of the mesh
// it started from), so the bound does not add up over levels.
//
// A mesh of the union at tolerance τ has at least the union's boundary vertices and a few
// triangles per patch; a union of many small patches (a medial axis's thousand balls) keeps
// that count whatever τ. Collapsing edges across patches goes below it. Every collapse is a
// half-edge collapse (the vertex kept stays where it was, on the union's boundary, with its
// balls), kept only when
//   - the mesh stays a closed, oriented manifold of the same topology (the link condition,
//     no vertex left with fewer than three neighbours);
//   - no new triangle turns over: it faces within 78 degrees of the triangle it replaces and
//     on the outer side of the spheres its corners lie on, and is not a sliver;
//   - every point of every new triangle is within max_error of the union's boundary: proven,
//     not sampled (the distance to the boundary is 1-Lipschitz, so its value at a
//     sub-triangle's centroid plus the sub-triangle's radius bounds it everywhere on it; the
//     value is exact outside the union and an upper bound inside, from BallGrid);
//   - every sample of the union's boundary (the input's vertices and a grid spaced
//     sample_spacing apart on each input triangle, pushed out onto its sphere, kept where no
//     other ball covers it) is within max_error - 0.6 sample_spacing of the mesh (a point of
//     the grid's cells is within 0.6 of the spacing of a sample, so within max_error of the
//     mesh, but for the cells that straddle an arc; the validator measures that side apart);
//   - no new triangle cuts through another (exact predicates, over a grid of the triangles).
// Collapses are tried cheapest first by the quadric error of the planes around each vertex.
// The result is checked once more for self-intersections (CGAL, exact predicates); should
// any be left (triangles lying in one plane), the input vertices that had collapsed into a
// cutting triangle's corners are locked and the simplification runs again, up to max_rounds
// times.
#pragma once

#include <cstddef>
#include <cstdint>

#include <ballmesh/balls.h>
#include <ballmesh/context.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh {

struct SimplifyOptions {
  // The most any mesh point may be from the union's boundary, and any boundary point from the
  // mesh, in input units. [Limit: > 0, finite]
  double max_error = 0;
  // Spacing of the union's boundary samples; 0: max_error / 4. [Limit: >= 0, < max_error]
  double sample_spacing = 0;
  // Stop once the mesh has this few triangles. [Default: 0, as few as the bound allows]
  std::size_t min_triangles = 0;
  // Simplifications run again with more vertices locked when the result cuts through itself.
  // [Default: 4]
  std::uint32_t max_rounds = 4;
};

struct SimplifyReport {
  std::size_t triangles_in = 0, triangles_out = 0;
  std::size_t collapses = 0;              // kept, in the last round
  std::size_t union_samples = 0;          // boundary samples checked against the mesh
  double mesh_to_union_bound = 0;         // the largest proven bound over the new triangles
  double union_to_mesh_max = 0;           // the largest sample distance to the mesh
  std::uint32_t rounds = 0;               // simplifications run (1 when nothing cut through)
  std::size_t locked_vertices = 0;        // input vertices locked by the last round
};

// Simplifies `mesh` (closed, oriented, manifold; its vertices on the union's boundary, as
// build_mesh makes them) within options.max_error of the union of `balls` into `out`, with
// the topology of `mesh` and no self-intersection. `out` keeps the input's vertex positions
// and vertex_balls for the vertices it keeps (in input order); each triangle's ball is one
// its corners lie on where they share one. Fails (out left empty) on an input that is not a
// closed oriented manifold, and when max_rounds could not remove every self-intersection.
[[nodiscard]] Status simplify_within_union(Context& context, const BallsView& balls, const Mesh& mesh,
                                           const SimplifyOptions& options, Mesh& out,
                                           SimplifyReport* report = nullptr) noexcept;

}  // namespace ballmesh
