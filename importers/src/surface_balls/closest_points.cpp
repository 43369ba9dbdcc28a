// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_balls/closest_points.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>

#include "detail/parallel.h"

namespace ballmesh::importers::surface {
namespace {

// Closest points only measure and place: no combinatorial decision rests on them, so plain
// double arithmetic is enough (as in the runtime's surface_distance).
using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

}  // namespace

struct ClosestPoints::Impl {
  Triangles triangles;
  std::vector<std::uint32_t> index;  // the mesh's triangle of each kept one
  Tree tree;
};

ClosestPoints::ClosestPoints(const Mesh& m) : impl_(std::make_unique<Impl>()) {
  for (std::size_t i = 0; i < m.triangle_count(); ++i) {
    const std::uint32_t* v = &m.triangles[3 * i];
    auto p = [&](std::uint32_t k) { return K::Point_3(m.positions[3 * k], m.positions[3 * k + 1], m.positions[3 * k + 2]); };
    const K::Triangle_3 t(p(v[0]), p(v[1]), p(v[2]));
    if (t.is_degenerate()) continue;
    impl_->triangles.push_back(t);
    impl_->index.push_back(std::uint32_t(i));
  }
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
  // Before the parallel queries: the tree builds its search structure lazily otherwise.
  impl_->tree.accelerate_distance_queries();
}

ClosestPoints::~ClosestPoints() = default;

std::vector<Closest> ClosestPoints::query(const ContextHooks& hooks, const std::vector<double>& points) const {
  const std::size_t n = points.size() / 3;
  std::vector<Closest> out(n);
  if (impl_->triangles.empty()) return out;
  detail::parallel_for(hooks, n, 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const K::Point_3 q(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
      const auto [p, it] = impl_->tree.closest_point_and_primitive(q);
      Closest& c = out[i];
      c.point = {p.x(), p.y(), p.z()};
      c.triangle = impl_->index[std::size_t(it - impl_->triangles.cbegin())];
      c.distance = std::sqrt(CGAL::squared_distance(p, q));
    }
  });
  return out;
}

}  // namespace ballmesh::importers::surface
