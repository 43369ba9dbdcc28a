// SPDX-License-Identifier: GPL-3.0-or-later
// Sampled two-sided distance between two triangle meshes, closest points from CGAL's AABB tree.
#include <ballmesh/surface.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "detail/parallel.h"

namespace ballmesh {
namespace {

// Closest-point queries only place points: no predicate decides anything here, so plain
// double arithmetic is enough.
using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Triangles triangles_of(const Mesh& m) {
  Triangles t;
  t.reserve(m.triangle_count());
  for (std::size_t i = 0; i < m.triangle_count(); ++i) {
    const std::uint32_t* v = &m.triangles[3 * i];
    auto p = [&](std::uint32_t k) { return K::Point_3(m.positions[3 * k], m.positions[3 * k + 1], m.positions[3 * k + 2]); };
    const K::Triangle_3 tri(p(v[0]), p(v[1]), p(v[2]));
    if (!tri.is_degenerate()) t.push_back(tri);  // a degenerate one has no closest point to give
  }
  return t;
}

// Distances from `samples` of one mesh to the other mesh's tree: the largest and the mean.
void one_way(const ContextHooks& hooks, const SurfaceSamples& samples, const Tree& tree, double& max, double& mean) {
  const std::size_t n = samples.triangle.size();
  std::vector<double> d(n);
  detail::parallel_for(hooks, n, 512, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const double* p = &samples.positions[3 * i];
      d[i] = std::sqrt(tree.squared_distance(K::Point_3(p[0], p[1], p[2])));
    }
  });
  max = 0;
  double sum = 0;  // summed in index order: the same figure however the work was split
  for (const double v : d) {
    max = std::max(max, v);
    sum += v;
  }
  mean = n ? sum / double(n) : 0;
}

Status checked(const Mesh& m, const char* which) {
  if (m.triangle_count() == 0) return {StatusCode::InvalidArgument, std::string("mesh ") + which + " has no triangles"};
  for (const double v : m.positions)
    if (!std::isfinite(v)) return {StatusCode::InvalidArgument, std::string("mesh ") + which + " has a non-finite coordinate"};
  return Status::success();
}

}  // namespace

Status surface_distance(Context& context, const Mesh& a, const Mesh& b, const SurfaceDistanceOptions& options,
                        SurfaceDistanceReport& report) noexcept {
  report = {};
  try {
    if (Status st = checked(a, "A"); !st.ok()) return st;
    if (Status st = checked(b, "B"); !st.ok()) return st;
    SurfaceSamples sa, sb;
    if (Status st = sample_surface(a, options.samples, options.seed, sa); !st.ok()) return {st.code, "mesh A: " + st.message};
    if (Status st = sample_surface(b, options.samples, options.seed + 1, sb); !st.ok()) return {st.code, "mesh B: " + st.message};
    const Triangles ta = triangles_of(a), tb = triangles_of(b);
    Tree tree_a(ta.begin(), ta.end()), tree_b(tb.begin(), tb.end());
    // Built here, before the parallel queries: the trees build their search structure lazily.
    tree_a.accelerate_distance_queries();
    tree_b.accelerate_distance_queries();
    one_way(context.hooks(), sa, tree_b, report.a_to_b_max, report.a_to_b_mean);
    one_way(context.hooks(), sb, tree_a, report.b_to_a_max, report.b_to_a_mean);
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (std::size_t i = 0; i < a.positions.size(); ++i) {
      lo[i % 3] = std::min(lo[i % 3], a.positions[i]);
      hi[i % 3] = std::max(hi[i % 3], a.positions[i]);
    }
    report.diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                (hi[2] - lo[2]) * (hi[2] - lo[2]));
    return Status::success();
  } catch (const std::bad_alloc&) {
    report = {};
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  } catch (const std::exception& e) {
    report = {};
    return Status::failure(StatusCode::Internal, "unexpected error: ", e.what());
  }
}

}  // namespace ballmesh
