// SPDX-License-Identifier: GPL-3.0-or-later
// Boundary arcs (DESIGN.md §3): the exposed parts of the circles where two spheres meet,
// found by walking around the edges of the dual complex. The arc that leaves a boundary
// vertex runs through the cells out of K to the first K facet, where it ends on the side it
// came from: the seed paper's "finding the correct neighbour", done combinatorially.
#include <iterator>
#include <vector>

#include "cgal/regular_triangulation.h"

namespace ballmesh::detail::cgal {
namespace {

struct Step {
  Cell_handle cell;
  int to_next;  // index in `cell` of the facet shared with the next cell
};

bool facet_marked(const Step& s) { return (s.cell->info().facet_in_complex >> s.to_next) & 1u; }

// The edge of R between the real balls c->vertex(i) and c->vertex(j): its arcs, or its full
// circle, when it is in K. Arcs run through the maximal runs of cells that are out of K,
// from the vertex one K facet has on the run's side to the next one's. An edge with no K
// facet around it is in K as a whole circle iff it is unattached and the two spheres meet.
Status trace_edge(const Rt& rt, Cell_handle c, int i, int j, std::vector<Step>& ring,
                  DualComplex& out, std::vector<std::uint8_t>& ball_in_complex,
                  UnionFind& components) {
  const Vertex_handle vi = c->vertex(i), vj = c->vertex(j);
  // Spheres that do not meet span no simplex of K (a coface's orthogonal sphere is
  // orthogonal to both, so no smaller than the edge's): no walk needed.
  const WPoint &pi = vi->point(), &pj = vj->point();
  if (CGAL::compare_weighted_squared_radius(pi, pj, 0.0) == CGAL::LARGER) return Status::success();

  ring.clear();
  auto circ = rt.incident_cells(c, i, j);
  const auto first = circ;
  do {
    const Cell_handle cur = circ;
    ++circ;
    const Cell_handle next = circ;
    ring.push_back({cur, cur->index(next)});
  } while (circ != first);

  bool any_facet = false;
  for (const Step& s : ring) any_facet |= facet_marked(s);

  const std::uint32_t bi = vi->info(), bj = vj->info();
  if (!any_facet) {
    // A circle with no boundary vertex: in K iff no neighbour of the edge covers the
    // circle's centre (the edge is unattached).
    for (const Step& s : ring) {
      const Vertex_handle apex = s.cell->vertex(s.to_next);
      if (!rt.is_infinite(apex) &&
          CGAL::power_side_of_bounded_power_sphere(pi, pj, apex->point()) == CGAL::ON_BOUNDED_SIDE)
        return Status::success();
    }
    CircleArc arc;
    arc.i = bi;
    arc.j = bj;
    out.arcs.push_back(arc);
  } else {
    // The circulation turns a -> b about the axis vi -> vj, where the first cell is
    // (vi, vj, a, b) and b is on the facet shared with the second cell.
    const Cell_handle c0 = ring[0].cell;
    const Vertex_handle a = c0->vertex(ring[0].to_next);
    Vertex_handle b;
    for (int k = 0; k < 4; ++k) {
      const Vertex_handle v = c0->vertex(k);
      if (v != vi && v != vj && v != a) b = v;
    }
    const bool positive = CGAL::orientation(vi->point().point(), vj->point().point(),
                                            a->point().point(), b->point().point()) == CGAL::POSITIVE;
    const std::size_t m = ring.size();
    for (std::size_t t = 0; t < m; ++t) {
      const Step& s = ring[t];
      if (!facet_marked(s)) continue;
      const Step& after = ring[(t + 1) % m];
      if (after.cell->info().in_complex) continue;
      // Arc starts on facet t, on the side of cell t+1, and runs to the next K facet.
      const int start = after.cell->info().bv[after.cell->index(s.cell)];
      std::size_t u = (t + 1) % m;
      while (!facet_marked(ring[u])) u = (u + 1) % m;
      const int end = ring[u].cell->info().bv[ring[u].to_next];
      if (start < 0 || end < 0)
        return {StatusCode::Internal, "an arc of the dual complex has no end point"};
      CircleArc arc;
      arc.i = bi;
      arc.j = bj;
      // In circulation order the arc goes start -> end, turning about vi -> vj in the
      // sense `positive`. On ball i it must turn positively about vj -> vi.
      if (positive) {
        arc.start = end;
        arc.end = start;
      } else {
        arc.start = start;
        arc.end = end;
      }
      arc.wraps = (u == t);
      out.arcs.push_back(arc);
    }
  }
  ++out.complex_edges;
  ball_in_complex[bi] = ball_in_complex[bj] = 1;
  components.unite(bi, bj);
  return Status::success();
}

}  // namespace

Status trace_boundary_arcs(Rt& rt, Progress& progress, std::size_t progress_base,
                           std::size_t progress_total, DualComplex& out,
                           std::vector<std::uint8_t>& ball_in_complex, UnionFind& components) {
  // Each edge once, from its lower-numbered ball, found among that ball's incident cells:
  // CGAL's edge iterator walks around every edge of every cell to find its canonical cell,
  // which costs more than the classification itself. stamp[j] == i + 1 marks the balls j
  // whose edge with ball i is done.
  const std::size_t n = ball_in_complex.size();
  std::vector<std::uint32_t> stamp(n, 0);
  std::vector<Cell_handle> cells;
  std::vector<Step> ring;
  const std::size_t per_vertex = (progress_total - progress_base) / (n + 1);
  std::size_t done = 0;
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v, ++done) {
    if ((done & 1023) == 0 &&
        !progress.report("classification", progress_base + done * per_vertex, progress_total))
      return {StatusCode::Cancelled, "cancelled"};
    if (!is_real(rt, v)) continue;
    const std::uint32_t bi = v->info();
    cells.clear();
    rt.incident_cells(v, std::back_inserter(cells));
    for (const Cell_handle c : cells) {
      const int i = c->index(v);
      for (int j = 0; j < 4; ++j) {
        if (j == i) continue;
        const Vertex_handle w = c->vertex(j);
        if (!is_real(rt, w) || w->info() < bi || stamp[w->info()] == bi + 1) continue;
        stamp[w->info()] = bi + 1;
        if (Status st = trace_edge(rt, c, i, j, ring, out, ball_in_complex, components); !st.ok())
          return st;
      }
    }
  }
  return Status::success();
}

}  // namespace ballmesh::detail::cgal
