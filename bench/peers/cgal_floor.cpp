// SPDX-License-Identifier: GPL-3.0-or-later
// The floor every union-of-balls method over a regular triangulation pays: the
// triangulation itself, with CGAL's defaults (Epick, spatial sort, sequential insertion).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>

#include <tbb/task_arena.h>

#include "peers.h"

namespace ballmesh::bench {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using WPoint = K::Weighted_point_3;

std::vector<WPoint> weighted_points(const std::vector<double>& xyzr) {
  std::vector<WPoint> points;
  points.reserve(xyzr.size() / 4);
  for (std::size_t i = 0; i + 3 < xyzr.size(); i += 4)
    points.emplace_back(K::Point_3(xyzr[i], xyzr[i + 1], xyzr[i + 2]), xyzr[i + 3] * xyzr[i + 3]);
  return points;
}
}  // namespace

std::size_t regular_triangulation(const std::vector<double>& xyzr, bool parallel) {
  const std::vector<WPoint> points = weighted_points(xyzr);
  if (!parallel) {
    CGAL::Regular_triangulation_3<K> rt;
    rt.insert(points.begin(), points.end());
    return rt.number_of_cells();
  }
  using Vb = CGAL::Regular_triangulation_vertex_base_3<K>;
  using Cb = CGAL::Regular_triangulation_cell_base_3<K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>;
  using Rt = CGAL::Regular_triangulation_3<K, Tds>;
  CGAL::Bbox_3 box;
  for (const WPoint& p : points) box += p.point().bbox();
  Rt::Lock_data_structure lock(box, 50);
  Rt rt(points.begin(), points.end(), &lock);
  return rt.number_of_cells();
}

}  // namespace ballmesh::bench
