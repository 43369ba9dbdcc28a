// SPDX-License-Identifier: GPL-3.0-or-later
// The boundary structure of a union of balls, read off its dual complex (DESIGN.md §1-3):
// boundary vertices where three spheres meet, circle arcs between them, isolated balls.
// Combinatorial decisions are made with CGAL's exact predicates; positions are doubles.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/status.h>

#include "detail/geometry.h"
#include "detail/progress.h"

namespace ballmesh::detail {

struct KeptTriangulation;  // remesh/kept_triangulation.h

// A point on the union's boundary where spheres ball[0..2] meet.
struct BoundaryVertex {
  std::uint32_t ball[3];  // ascending
  // Which of the two points where the three spheres meet: 1 on the side the normal
  // (c1 - c0) × (c2 - c0) points to, else 0. Exact (from the orientation of the dual cell on
  // this side), and unlike that cell's fourth ball the same in a tile as in the whole input.
  std::uint8_t side;
};

// An exposed arc of the circle S_i ∩ S_j. On the patch of ball i it runs from `start` to
// `end` turning positively about the axis c_i - c_j (so that the exposed part of S_i lies
// on its left seen from outside); on the patch of ball j it runs backwards.
// A full circle has start == end == -1. Always i < j.
struct CircleArc {
  std::uint32_t i = kNone, j = kNone;
  std::int32_t start = -1, end = -1;
  // start and end are the two boundary vertices of a single dual triangle, with the arc
  // going all the way round the circle between them (it is nearly whole when they are close).
  bool wraps = false;
};

struct DualComplex {
  std::vector<BoundaryVertex> vertices;
  // Where each vertex lies (boundary_vertex_point), placed once the triangulation is freed:
  // kept with the vertices, 24 bytes each were 89 MB of the loose 1M union's peak while
  // the triangulation was classified. The patch stage takes them as its first positions.
  std::vector<Vec3> vertex_points;
  std::vector<CircleArc> arcs;
  std::vector<std::uint32_t> isolated_balls;  // balls exposed as a whole sphere
  std::uint32_t hidden_balls = 0;             // balls with no exposed part
  Topology topology;
  // Simplex counts of the dual complex, for reports.
  std::uint64_t complex_vertices = 0, complex_edges = 0, complex_triangles = 0,
                complex_cells = 0;
  double seconds_triangulation = 0;  // building the regular triangulation alone
  // Computed for a tile only (compute_dual_complex with `owned`): K's simplices whose lowest
  // ball is owned, and K's edges (i, j), i < j, with i owned. Over the tiles they add up to
  // the whole input's: K near an owned ball depends only on the balls meeting it.
  std::uint64_t owned_vertices = 0, owned_edges = 0, owned_triangles = 0, owned_cells = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> owned_edge_list;
};

// Where the spheres of v's three balls meet on v's side.
Vec3 boundary_vertex_point(const std::vector<Ball>& balls, const BoundaryVertex& v);

// Computes the dual complex of `balls` (at least one ball, all radii > 0). The output is in
// a canonical order (vertices by balls and side, arcs by balls and start), independent of how the
// triangulation happens to store its cells.
// Returns Cancelled when `progress` asks to stop.
// With `owned` (a flag per ball), also counts the owned simplices above.
// The triangulation is built with CGAL's parallel insertion when the context's parallel_for
// is TBB's (tbb_arena_available) and there are at least parallel_insertion_min() balls;
// otherwise sequentially. Both give the same complex; a Debug log line says which ran.
// With `kept`, the triangulation is the one kept from the last call with it, brought to these
// balls where its cells stay regular (remesh/kept_triangulation.h), or built afresh into it;
// either way the one a fresh insertion gives, so the complex is the same.
Status compute_dual_complex(const std::vector<Ball>& balls, Progress& progress,
                            DualComplex& out, const std::vector<std::uint8_t>* owned = nullptr,
                            KeptTriangulation* kept = nullptr);

// The smallest input CGAL's parallel insertion is used for, and a way for tests to lower it
// (process-wide; returns the previous value).
std::size_t parallel_insertion_min();
std::size_t set_parallel_insertion_min(std::size_t balls);

}  // namespace ballmesh::detail
