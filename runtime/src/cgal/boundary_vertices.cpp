// SPDX-License-Identifier: GPL-3.0-or-later
// Boundary vertices (the seed paper's singular points, DESIGN.md §2): the points where the
// three spheres of a dual-complex triangle meet, on the sides whose cell is out of K.
#include <algorithm>
#include <cmath>

#include "cgal/regular_triangulation.h"

namespace ballmesh::detail::cgal {
namespace {

// Which side of the facet (c, k) c's apex is on, as BoundaryVertex::side (of the three
// balls in ascending order): exact.
template <class CellHandle>
std::uint8_t side_of_apex(CellHandle c, int k) {
  using Vertex_handle = decltype(c->vertex(0));
  Vertex_handle v[3] = {c->vertex((k + 1) & 3), c->vertex((k + 2) & 3), c->vertex((k + 3) & 3)};
  std::sort(v, v + 3, [](Vertex_handle x, Vertex_handle y) { return x->info() < y->info(); });
  const CGAL::Orientation side =
      CGAL::orientation(v[0]->point().point(), v[1]->point().point(), v[2]->point().point(),
                        c->vertex(k)->point().point());
  return side == CGAL::NEGATIVE ? 0 : 1;
}

}  // namespace

template <class Rt>
void add_boundary_vertices(const Rt& rt, typename Rt::Cell_handle c, int k, std::int32_t first,
                           DualComplex& out) {
  using Cell_handle = typename Rt::Cell_handle;
  const auto mirror = rt.mirror_facet({c, k});
  const Cell_handle c2 = mirror.first;
  const int k2 = mirror.second;
  const bool c_out = !c->info().in_complex, c2_out = !c2->info().in_complex;
  if (!c_out && !c2_out) return;
  // The vertex facing c's apex, and the one facing c2's; placed later (boundary_vertex_point).
  const std::uint8_t side_of_c = side_of_apex(c, k);
  BoundaryVertex base{{c->vertex((k + 1) & 3)->info(), c->vertex((k + 2) & 3)->info(),
                       c->vertex((k + 3) & 3)->info()},
                      0};
  std::sort(base.ball, base.ball + 3);
  std::int32_t at = first;
  auto add = [&](Cell_handle cell, int index, std::uint8_t side) {
    cell->info().bv[index] = at;
    BoundaryVertex& v = out.vertices[std::size_t(at++)];
    v = base;
    v.side = side;
  };
  if (c_out) add(c, k, side_of_c);
  if (c2_out) add(c2, k2, std::uint8_t(1 - side_of_c));
}

template void add_boundary_vertices(const SequentialRt&, SequentialRt::Cell_handle, int, std::int32_t, DualComplex&);
template void add_boundary_vertices(const ParallelRt&, ParallelRt::Cell_handle, int, std::int32_t, DualComplex&);

}  // namespace ballmesh::detail::cgal

namespace ballmesh::detail {

Vec3 boundary_vertex_point(const std::vector<Ball>& balls, const BoundaryVertex& v) {
  // From the balls in ascending order, so that the same facet reached from either side, in
  // any vertex order, and in a tile as in the whole input, gives bit-identical points.
  const Ball& b0 = balls[v.ball[0]];
  const Ball& b1 = balls[v.ball[1]];
  const Ball& b2 = balls[v.ball[2]];
  // Orthocentre of the three balls in their plane (relative to b0):
  // x = (α (b × n) + β (n × a)) / (2|n|²) with 2x·a = α, 2x·b = β. The points are z ± d·n̂.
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
  return v.side ? z + d * nhat : z - d * nhat;
}

}  // namespace ballmesh::detail
