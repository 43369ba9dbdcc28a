// SPDX-License-Identifier: GPL-3.0-or-later
#include "polar/delaunay_poles.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <utility>

namespace ballmesh::importers::polar {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, K>;  // the sample's index
using Cb = CGAL::Triangulation_cell_base_with_info_3<std::int32_t, K, CGAL::Delaunay_triangulation_cell_base_3<K>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Dt = CGAL::Delaunay_triangulation_3<K, Tds>;
using Point = K::Point_3;

std::array<std::uint32_t, 4> corners(Dt::Cell_handle c) {
  std::array<std::uint32_t, 4> k{c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()};
  std::sort(k.begin(), k.end());
  return k;
}

std::array<double, 3> sub(const Point& a, const Point& b) { return {a.x() - b.x(), a.y() - b.y(), a.z() - b.z()}; }

// The unit normal of cell c's facet opposite corner k, pointing away from that corner.
std::array<double, 3> facet_normal_away(Dt::Cell_handle c, int k) {
  const Point& p0 = c->vertex((k + 1) & 3)->point();
  const auto u = sub(c->vertex((k + 2) & 3)->point(), p0), v = sub(c->vertex((k + 3) & 3)->point(), p0);
  std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  if (dot(n, sub(c->vertex(k)->point(), p0)) > 0) n = {-n[0], -n[1], -n[2]};
  const double l = std::sqrt(dot(n, n));
  return l > 0 ? std::array<double, 3>{n[0] / l, n[1] / l, n[2] / l} : std::array<double, 3>{0, 0, 0};
}

}  // namespace

bool compute_poles(const std::vector<double>& points, DelaunayPoles& out) {
  out = {};
  const std::size_t n = points.size() / 3;
  std::vector<std::pair<Point, std::uint32_t>> input;
  input.reserve(n);
  for (std::size_t i = 0; i < n; ++i) input.emplace_back(Point(points[3 * i], points[3 * i + 1], points[3 * i + 2]), std::uint32_t(i));
  // The Delaunay triangulation is unique (CGAL's symbolic perturbation settles cospherical
  // points), so the random order of its spatial sort does not change it; everything taken
  // from it below is ordered by sample indices, never by storage order.
  // As in the runtime's dual complex (runtime/src/cgal/dual_complex.cpp): CGAL 5.5 leaves a
  // per-thread insertion table filled when an insertion throws (out of memory), so this
  // thread's later triangulations are refused rather than trusted.
  static thread_local bool insertion_interrupted = false;
  if (insertion_interrupted)
    throw std::runtime_error("an earlier out-of-memory inside CGAL's triangulation on this thread left CGAL 5.5's "
                             "per-thread insertion table inconsistent; call from another thread");
  Dt dt;
  try {
    dt.insert(input.begin(), input.end());
  } catch (...) {
    insertion_interrupted = true;
    throw;
  }
  if (dt.dimension() < 3) return false;

  std::vector<std::pair<std::array<std::uint32_t, 4>, Dt::Cell_handle>> order;
  order.reserve(dt.number_of_finite_cells());
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) order.emplace_back(corners(c), c);
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  out.cells.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i].second->info() = std::int32_t(i);
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    if (dt.is_infinite(c)) c->info() = kAtInfinity;

  auto point = [&](std::uint32_t k) { return Point(points[3 * k], points[3 * k + 1], points[3 * k + 2]); };
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto& [key, c] = order[i];
    PoleCell& cell = out.cells[i];
    // Corners in sample order, so the floating-point centre does not depend on how CGAL
    // stored the cell.
    const Point p0 = point(key[0]);
    const Point o = CGAL::circumcenter(p0, point(key[1]), point(key[2]), point(key[3]));
    cell.center = {o.x(), o.y(), o.z()};
    cell.radius = std::sqrt(CGAL::squared_distance(o, p0));
    // A flat cell (four cocircular samples: the corners of a planar quad) has no circumcentre;
    // rounding gives some point anyway. Trust the centre only if all four corners are at one
    // distance from it.
    double spread = 0;
    for (int k = 1; k < 4; ++k)
      spread = std::max(spread, std::fabs(std::sqrt(CGAL::squared_distance(o, point(key[std::size_t(k)]))) - cell.radius));
    cell.usable = std::isfinite(o.x()) && std::isfinite(o.y()) && std::isfinite(o.z()) && std::isfinite(cell.radius) &&
                  cell.radius > 0 && spread <= 1e-6 * cell.radius;
    for (int k = 0; k < 4; ++k) {
      int j = 0;
      while (c->vertex(j)->info() != key[std::size_t(k)]) ++j;
      const Dt::Cell_handle across = c->neighbor(j);
      cell.neighbour[std::size_t(k)] = across->info();
      if (across->info() == kAtInfinity && cell.usable) {
        const auto m = facet_normal_away(c, j);
        cell.hull_depth[std::size_t(k)] = dot(sub(o, c->vertex((j + 1) & 3)->point()), m) / cell.radius;
      }
    }
  }

  out.samples.resize(n);
  std::vector<std::int32_t> around;
  std::vector<Dt::Cell_handle> handles;
  for (auto it = dt.finite_vertices_begin(); it != dt.finite_vertices_end(); ++it) {
    const Dt::Vertex_handle v = it;
    const std::uint32_t s = v->info();
    const Point sp = v->point();
    handles.clear();
    dt.finite_incident_cells(v, std::back_inserter(handles));
    around.clear();
    for (const auto& h : handles) around.push_back(h->info());
    std::sort(around.begin(), around.end());  // cell order, not storage order: same sums every run
    SamplePoles& poles = out.samples[s];
    std::array<double, 3> outward{0, 0, 0};
    bool hull = false;
    double farthest = -1;
    for (const std::int32_t id : around) {
      const Dt::Cell_handle c = order[std::size_t(id)].second;
      for (int j = 0; j < 4; ++j) {
        if (c->vertex(j) == v || !dt.is_infinite(c->neighbor(j))) continue;
        hull = true;
        const auto m = facet_normal_away(c, j);
        for (int k = 0; k < 3; ++k) outward[std::size_t(k)] += m[std::size_t(k)];
      }
      const PoleCell& cell = out.cells[std::size_t(id)];
      if (!cell.usable) continue;
      const std::array<double, 3> d{cell.center[0] - sp.x(), cell.center[1] - sp.y(), cell.center[2] - sp.z()};
      if (dot(d, d) > farthest) {  // ties keep the lower cell index
        farthest = dot(d, d);
        poles.plus = id;
        poles.plus_direction = d;
      }
    }
    if (hull) {
      poles.plus = kAtInfinity;
      poles.plus_direction = outward;
    }
    if (poles.plus == kNoPole) continue;
    farthest = -1;
    for (const std::int32_t id : around) {
      const PoleCell& cell = out.cells[std::size_t(id)];
      if (!cell.usable || id == poles.plus) continue;
      const std::array<double, 3> d{cell.center[0] - sp.x(), cell.center[1] - sp.y(), cell.center[2] - sp.z()};
      if (dot(d, poles.plus_direction) < 0 && dot(d, d) > farthest) {
        farthest = dot(d, d);
        poles.minus = id;
      }
    }
  }
  return true;
}

}  // namespace ballmesh::importers::polar
