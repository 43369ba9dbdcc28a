// SPDX-License-Identifier: GPL-3.0-or-later
// The regular triangulation the dual complex lives in, and the per-cell data the
// classification leaves on it. Private to runtime/src/cgal/.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <array>
#include <cstdint>
#include <vector>

#include "detail/dual_complex.h"
#include "detail/union_find.h"

namespace ballmesh::detail::cgal {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

struct CellInfo {
  std::uint32_t id = 0;
  bool in_complex = false;
  std::uint8_t facet_in_complex = 0;  // bit k: the facet opposite vertex k is in K
  // bv[k]: the boundary vertex of facet k on this cell's side, or -1.
  std::array<std::int32_t, 4> bv{{-1, -1, -1, -1}};
};

// With Discard_hidden_points a cell only ever asks its hidden-point container for end():
// an empty one saves the std::list every cell would otherwise carry (24 bytes of 120; about
// 100 bytes per ball, at 4.3 cells per ball in the benchmark's blobs).
struct NoHiddenPoints {
  using iterator = const K::Weighted_point_3*;
  using const_iterator = const K::Weighted_point_3*;
  iterator end() const { return nullptr; }
};

using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, K, Vb0>;
using Cb0 = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>,
                                                    CGAL::Discard_hidden_points, NoHiddenPoints>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<CellInfo, K, Cb0>;

// The same triangulation in two storages. CGAL's parallel insertion (TBB, its cells and
// vertices in a Concurrent_compact_container on tbbmalloc) needs the parallel one, which a
// single thread fills about 18% slower than the sequential Compact_container (the 1M blob:
// 4.95 s against 4.20 s). The regular triangulation itself does not depend on the insertion
// order (CGAL's symbolic perturbation), so both give the same complex.
template <class ConcurrencyTag>
using RegularTriangulation =
    CGAL::Regular_triangulation_3<K, CGAL::Triangulation_data_structure_3<Vb, Cb, ConcurrencyTag>>;
using SequentialRt = RegularTriangulation<CGAL::Sequential_tag>;
using ParallelRt = RegularTriangulation<CGAL::Parallel_tag>;

using WPoint = K::Weighted_point_3;
using Point = K::Point_3;

// Vertex info of the four phantom points (info >= kPhantom); real balls keep their index.
constexpr std::uint32_t kPhantom = 0xFFFFFFF0u;

template <class Rt>
bool is_real(const Rt& rt, typename Rt::Vertex_handle v) {
  return !rt.is_infinite(v) && v->info() < kPhantom;
}

template <class Rt>
bool cell_is_real(const Rt& rt, typename Rt::Cell_handle c) {
  for (int k = 0; k < 4; ++k)
    if (!is_real(rt, c->vertex(k))) return false;
  return true;
}

template <class CellHandle>
bool facet_in_complex(CellHandle c, int k) { return (c->info().facet_in_complex >> k) & 1u; }

// How many boundary vertices facet (c, k) of K has: one per side whose cell is out of K.
template <class CellHandle>
int boundary_vertex_count(CellHandle c, int k) {
  return int(!c->info().in_complex) + int(!c->neighbor(k)->info().in_complex);
}

// For facet (c, k) of K: writes the boundary vertex of each side whose cell is out of K to
// out.vertices[first], [first + 1] (already sized) and records its index in that cell's
// CellInfo::bv (DESIGN.md §2). Touches only this facet's data: safe on several threads.
// (Instantiated for SequentialRt and ParallelRt.)
template <class Rt>
void add_boundary_vertices(const Rt& rt, typename Rt::Cell_handle c, int k, std::int32_t first,
                           DualComplex& out);

// Walks around every edge of R between real balls: edges of K become arcs between boundary
// vertices, or full circles (DESIGN.md §3). Marks the balls of K's edges in
// `ball_in_complex`, joins them in `components`, counts K's edges (and, with `owned`, lists
// those from an owned ball). (Instantiated for SequentialRt and ParallelRt.)
template <class Rt>
Status trace_boundary_arcs(Rt& rt, Progress& progress, std::size_t progress_base,
                           std::size_t progress_total, DualComplex& out,
                           std::vector<std::uint8_t>& ball_in_complex, UnionFind& components,
                           const std::vector<std::uint8_t>* owned);

}  // namespace ballmesh::detail::cgal
