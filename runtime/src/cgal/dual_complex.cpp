// SPDX-License-Identifier: GPL-3.0-or-later
// The dual complex of a union of balls (Edelsbrunner 1995, as used by Tam and Heidrich):
// the regular triangulation R of the weighted centres, each simplex classified as in or out
// of the complex K at alpha 0 with CGAL's exact predicates, then read off as boundary
// vertices and arcs (DESIGN.md §1-3).
//
// Four phantom points of weight 0, far outside the union, make R three-dimensional for any
// input (one ball, collinear or coplanar centres) and keep every real simplex interior. A
// phantom's power is positive everywhere on the union, so no simplex that has one is in K.

#include "detail/dual_complex.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>

namespace ballmesh::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

struct CellInfo {
  std::uint32_t id = 0;
  bool in_complex = false;
  std::uint8_t facet_in_complex = 0;  // bit k: the facet opposite vertex k is in K
  // bv[k]: the boundary vertex of facet k on this cell's side, or -1.
  std::array<std::int32_t, 4> bv{{-1, -1, -1, -1}};
};

using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, K, Vb0>;
using Cb0 = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>,
                                                    CGAL::Discard_hidden_points>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<CellInfo, K, Cb0>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Rt = CGAL::Regular_triangulation_3<K, Tds>;

using WPoint = K::Weighted_point_3;
using Point = K::Point_3;
using Cell_handle = Rt::Cell_handle;
using Vertex_handle = Rt::Vertex_handle;

constexpr std::uint32_t kPhantom = 0xFFFFFFF0u;  // info of phantom vertices (>= means phantom)

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a); b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }
 private:
  std::vector<std::uint32_t> parent_;
};

Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

bool is_real(const Rt& rt, Vertex_handle v) {
  return !rt.is_infinite(v) && v->info() < kPhantom;
}

bool cell_is_real(const Rt& rt, Cell_handle c) {
  for (int k = 0; k < 4; ++k)
    if (!is_real(rt, c->vertex(k))) return false;
  return true;
}

// Boundary vertices of facet (c, k): the two points where the three spheres meet,
// z ± d·n̂, with n̂ pointing towards c's apex. Returns false when they do not meet.
struct FacetPoints {
  Vec3 toward_c, away_from_c;
};

FacetPoints facet_points(const std::vector<Ball>& balls, const Rt& rt, Cell_handle c, int k) {
  // Computed from the balls in ascending order, so that the same facet reached from either
  // side, in any vertex order, gives bit-identical points.
  Vertex_handle v[3] = {c->vertex((k + 1) & 3), c->vertex((k + 2) & 3), c->vertex((k + 3) & 3)};
  std::sort(v, v + 3, [](Vertex_handle x, Vertex_handle y) { return x->info() < y->info(); });
  const Ball& b0 = balls[v[0]->info()];
  const Ball& b1 = balls[v[1]->info()];
  const Ball& b2 = balls[v[2]->info()];
  // Orthocentre of the three balls in their plane (relative to b0):
  // x = (α (b × n) + β (n × a)) / (2|n|²) with 2x·a = α, 2x·b = β.
  const Vec3 a = b1.c - b0.c, b = b2.c - b0.c;
  const Vec3 n = glm::cross(a, b);
  const double nn = glm::dot(n, n);
  const double alpha = glm::dot(a, a) - b1.r * b1.r + b0.r * b0.r;
  const double beta = glm::dot(b, b) - b2.r * b2.r + b0.r * b0.r;
  const Vec3 x = (alpha * glm::cross(b, n) + beta * glm::cross(n, a)) / (2.0 * nn);
  const double w = glm::dot(x, x) - b0.r * b0.r;  // power of the orthocentre
  const double d = std::sqrt(std::max(0.0, -w));
  const Vec3 nhat = n / std::sqrt(nn);
  const Vec3 z = b0.c + x;
  const Vec3 plus = z + d * nhat, minus = z - d * nhat;
  // The exact side of c's apex decides which point faces it; n̂ is only placed in doubles.
  const CGAL::Orientation side =
      CGAL::orientation(v[0]->point().point(), v[1]->point().point(), v[2]->point().point(),
                        c->vertex(k)->point().point());
  return side == CGAL::NEGATIVE ? FacetPoints{minus, plus} : FacetPoints{plus, minus};
}

// Sorts vertices by (balls, apex) and arcs by (i, j, start), with i < j on every arc, so the
// output does not depend on the triangulation's internal storage order (its point location
// walks are randomised).
void canonicalize(DualComplex& out) {
  const std::size_t nv = out.vertices.size();
  std::vector<std::uint32_t> order(nv);
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](std::uint32_t v) {
    const BoundaryVertex& b = out.vertices[v];
    return std::make_tuple(b.ball[0], b.ball[1], b.ball[2], b.apex);
  };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  std::vector<std::int32_t> rank(nv);
  std::vector<BoundaryVertex> sorted(nv);
  for (std::size_t k = 0; k < nv; ++k) {
    rank[order[k]] = std::int32_t(k);
    sorted[k] = out.vertices[order[k]];
  }
  out.vertices.swap(sorted);
  for (CircleArc& a : out.arcs) {
    if (a.start >= 0) {
      a.start = rank[std::size_t(a.start)];
      a.end = rank[std::size_t(a.end)];
    }
    if (a.i > a.j) {
      std::swap(a.i, a.j);
      std::swap(a.start, a.end);
    }
  }
  std::sort(out.arcs.begin(), out.arcs.end(), [](const CircleArc& x, const CircleArc& y) {
    return std::tie(x.i, x.j, x.start, x.end) < std::tie(y.i, y.j, y.start, y.end);
  });
}

}  // namespace

Status compute_dual_complex(const std::vector<Ball>& balls, Progress& progress,
                            DualComplex& out) {
  out = DualComplex{};
  const std::size_t n = balls.size();

  // Bounding box of the balls, for the phantoms.
  Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  double rmax = 0;
  for (const Ball& b : balls) {
    lo = glm::min(lo, b.c - b.r);
    hi = glm::max(hi, b.c + b.r);
    rmax = std::max(rmax, b.r);
  }
  const Vec3 mid = 0.5 * (lo + hi);
  const double extent = std::max(glm::length(hi - lo), rmax) + 1.0e-30;
  // A regular tetrahedron around the union, its corners 10 extents away: a phantom's power
  // on the union is then at least (9 extents)², far above any ball's.
  const double s = 10.0 * extent;
  const Vec3 phantom[4] = {mid + s * Vec3(1, 1, 1), mid + s * Vec3(1, -1, -1),
                           mid + s * Vec3(-1, 1, -1), mid + s * Vec3(-1, -1, 1)};

  std::vector<std::pair<WPoint, std::uint32_t>> points;
  points.reserve(n + 4);
  for (std::uint32_t i = 0; i < n; ++i)
    points.emplace_back(WPoint(Point(balls[i].c.x, balls[i].c.y, balls[i].c.z),
                               balls[i].r * balls[i].r),
                        i);
  for (std::uint32_t k = 0; k < 4; ++k)
    points.emplace_back(WPoint(Point(phantom[k].x, phantom[k].y, phantom[k].z), 0.0),
                        kPhantom + k);

  if (!progress.report("triangulation", 0, 1)) return {StatusCode::Cancelled, "cancelled"};
  Rt rt;
  rt.insert(points.begin(), points.end());
  if (!progress.report("triangulation", 1, 1)) return {StatusCode::Cancelled, "cancelled"};
  if (rt.dimension() != 3)
    return {StatusCode::Internal, "regular triangulation is not three-dimensional"};

  auto power_sign_le_zero = [](const WPoint& p, const WPoint& q, const WPoint& r,
                               const WPoint& t) {
    return CGAL::compare_weighted_squared_radius(p, q, r, t, 0.0) != CGAL::LARGER;
  };

  // 1. Cells: in K iff the orthosphere's weight is <= 0 (its power vertex lies in U).
  std::uint32_t cell_count = 0;
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c) {
    CellInfo& info = c->info();
    info = CellInfo{};
    info.id = cell_count++;
    if (rt.is_infinite(c) || !cell_is_real(rt, c)) continue;
    info.in_complex = power_sign_le_zero(c->vertex(0)->point(), c->vertex(1)->point(),
                                         c->vertex(2)->point(), c->vertex(3)->point());
    if (info.in_complex) ++out.complex_cells;
  }

  // 2. Facets: in K iff a side cell is, or (both out) the facet is unattached and its own
  // orthosphere weight is <= 0. A side whose cell is out carries one boundary vertex.
  std::size_t done = 0;
  const std::size_t facet_total = rt.number_of_finite_facets();
  for (auto f = rt.finite_facets_begin(); f != rt.finite_facets_end(); ++f, ++done) {
    if ((done & 4095) == 0 && !progress.report("classification", done, 3 * facet_total))
      return {StatusCode::Cancelled, "cancelled"};
    const Cell_handle c = f->first;
    const int k = f->second;
    const auto mirror = rt.mirror_facet(*f);
    const Cell_handle c2 = mirror.first;
    const int k2 = mirror.second;
    const Vertex_handle v0 = c->vertex((k + 1) & 3), v1 = c->vertex((k + 2) & 3),
                        v2 = c->vertex((k + 3) & 3);
    if (!is_real(rt, v0) || !is_real(rt, v1) || !is_real(rt, v2)) continue;
    bool in = c->info().in_complex || c2->info().in_complex;
    if (!in) {
      const WPoint &p0 = v0->point(), &p1 = v1->point(), &p2 = v2->point();
      const bool attached =
          (!rt.is_infinite(c->vertex(k)) &&
           CGAL::power_side_of_bounded_power_sphere(p0, p1, p2, c->vertex(k)->point()) ==
               CGAL::ON_BOUNDED_SIDE) ||
          (!rt.is_infinite(c2->vertex(k2)) &&
           CGAL::power_side_of_bounded_power_sphere(p0, p1, p2, c2->vertex(k2)->point()) ==
               CGAL::ON_BOUNDED_SIDE);
      in = !attached && CGAL::compare_weighted_squared_radius(p0, p1, p2, 0.0) != CGAL::LARGER;
    }
    if (!in) continue;
    ++out.complex_triangles;
    c->info().facet_in_complex |= std::uint8_t(1u << k);
    c2->info().facet_in_complex |= std::uint8_t(1u << k2);
    const bool c_out = !c->info().in_complex, c2_out = !c2->info().in_complex;
    if (!c_out && !c2_out) continue;
    const FacetPoints pts = facet_points(balls, rt, c, k);
    BoundaryVertex base{{v0->info(), v1->info(), v2->info()}, kNone, Vec3(0)};
    std::sort(base.ball, base.ball + 3);
    if (c_out) {
      c->info().bv[k] = std::int32_t(out.vertices.size());
      out.vertices.push_back(base);
      out.vertices.back().apex = rt.is_infinite(c->vertex(k)) ? kNone : c->vertex(k)->info();
      out.vertices.back().p = pts.toward_c;
    }
    if (c2_out) {
      c2->info().bv[k2] = std::int32_t(out.vertices.size());
      out.vertices.push_back(base);
      out.vertices.back().apex = rt.is_infinite(c2->vertex(k2)) ? kNone : c2->vertex(k2)->info();
      out.vertices.back().p = pts.away_from_c;
    }
  }

  // 3. Edges: walk around each real edge. Arcs run through the maximal runs of cells that
  // are out of K, from the vertex one K facet has on the run's side to the next one's.
  // An edge with no K facet around it is in K as a whole circle iff it is unattached and
  // the two spheres meet.
  std::vector<std::uint8_t> ball_in_complex(n, 0);
  UnionFind components(n);
  struct Step {
    Cell_handle cell;
    int to_next;  // index in `cell` of the facet shared with the next cell
  };
  std::vector<Step> ring;
  std::vector<std::uint32_t> apexes;
  done = 0;
  const std::size_t edge_total = rt.number_of_finite_edges();
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e, ++done) {
    if ((done & 4095) == 0 &&
        !progress.report("classification", facet_total + 2 * done, 3 * facet_total))
      return {StatusCode::Cancelled, "cancelled"};
    const Vertex_handle vi = e->first->vertex(e->second), vj = e->first->vertex(e->third);
    if (!is_real(rt, vi) || !is_real(rt, vj)) continue;
    ring.clear();
    auto circ = rt.incident_cells(*e);
    const auto first = circ;
    do {
      const Cell_handle cur = circ;
      ++circ;
      const Cell_handle next = circ;
      ring.push_back({cur, cur->index(next)});
    } while (circ != first);

    bool any_facet = false;
    for (const Step& s : ring) any_facet |= (s.cell->info().facet_in_complex >> s.to_next) & 1u;

    const std::uint32_t bi = vi->info(), bj = vj->info();
    if (!any_facet) {
      // A circle with no boundary vertex: in K iff the spheres meet and no neighbour
      // of the edge covers the circle's centre (the edge is unattached).
      const WPoint &pi = vi->point(), &pj = vj->point();
      if (CGAL::compare_weighted_squared_radius(pi, pj, 0.0) == CGAL::LARGER) continue;
      bool attached = false;
      for (const Step& s : ring) {
        const Vertex_handle apex = s.cell->vertex(s.to_next);
        if (!rt.is_infinite(apex) &&
            CGAL::power_side_of_bounded_power_sphere(pi, pj, apex->point()) ==
                CGAL::ON_BOUNDED_SIDE) {
          attached = true;
          break;
        }
      }
      if (attached) continue;
      CircleArc arc;
      arc.i = bi;
      arc.j = bj;
      out.arcs.push_back(arc);
    } else {
      // The circulation turns a → b about the axis vi → vj, where the first cell is
      // (vi, vj, a, b) and b is on the facet shared with the second cell.
      const Cell_handle c0 = ring[0].cell;
      const Vertex_handle a = c0->vertex(ring[0].to_next);
      Vertex_handle b;
      for (int k = 0; k < 4; ++k) {
        const Vertex_handle v = c0->vertex(k);
        if (v != vi && v != vj && v != a) b = v;
      }
      const bool positive = CGAL::orientation(vi->point().point(), vj->point().point(),
                                              a->point().point(), b->point().point()) ==
                            CGAL::POSITIVE;
      const std::size_t m = ring.size();
      for (std::size_t t = 0; t < m; ++t) {
        const Step& s = ring[t];
        if (!((s.cell->info().facet_in_complex >> s.to_next) & 1u)) continue;
        const Step& after = ring[(t + 1) % m];
        if (after.cell->info().in_complex) continue;
        // Arc starts on facet t, on the side of cell t+1, and runs to the next K facet.
        const int start = after.cell->info().bv[after.cell->index(s.cell)];
        std::size_t u = (t + 1) % m;
        while (!((ring[u].cell->info().facet_in_complex >> ring[u].to_next) & 1u))
          u = (u + 1) % m;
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
  }

  // 4. Vertices: a ball with no K edge is exposed whole iff its centre lies in its own
  // power cell (no neighbour's power at the centre is smaller); otherwise it is hidden.
  std::vector<Vertex_handle> adjacent;
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    if (!is_real(rt, v) || ball_in_complex[v->info()]) continue;
    adjacent.clear();
    rt.finite_adjacent_vertices(v, std::back_inserter(adjacent));
    const Point centre = v->point().point();
    bool covered = false;
    for (const Vertex_handle w : adjacent) {
      if (CGAL::compare_power_distance(centre, w->point(), v->point()) == CGAL::SMALLER) {
        covered = true;
        break;
      }
    }
    if (!covered) {
      ball_in_complex[v->info()] = 1;
      out.isolated_balls.push_back(v->info());
    }
  }
  std::sort(out.isolated_balls.begin(), out.isolated_balls.end());

  // Topology of K: b0 from its edges, b2 from the components of the complement (cells out
  // of K joined through facets out of K, less the outer one), b1 from the Euler formula.
  std::uint32_t b0 = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!ball_in_complex[i]) {
      ++out.hidden_balls;
      continue;
    }
    ++out.complex_vertices;
    if (components.find(i) == i) ++b0;
  }
  UnionFind outside(cell_count);
  std::uint32_t out_cells = 0;
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c) {
    if (c->info().in_complex) continue;
    ++out_cells;
    for (int k = 0; k < 4; ++k) {
      const Cell_handle nb = c->neighbor(k);
      if (!nb->info().in_complex && !((c->info().facet_in_complex >> k) & 1u))
        outside.unite(c->info().id, nb->info().id);
    }
  }
  std::uint32_t outside_components = 0;
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c)
    if (!c->info().in_complex && outside.find(c->info().id) == c->info().id)
      ++outside_components;
  (void)out_cells;
  const std::int64_t chi = std::int64_t(out.complex_vertices) - std::int64_t(out.complex_edges) +
                           std::int64_t(out.complex_triangles) - std::int64_t(out.complex_cells);
  out.topology.components = b0;
  out.topology.voids = outside_components - 1;
  const std::int64_t b1 = std::int64_t(b0) + std::int64_t(out.topology.voids) - chi;
  if (b1 < 0) return {StatusCode::Internal, "dual complex has a negative Betti number"};
  out.topology.tunnels = std::uint32_t(b1);
  canonicalize(out);
  progress.report("classification", 1, 1);
  return Status::success();
}

}  // namespace ballmesh::detail
