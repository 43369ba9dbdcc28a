// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/triangle_cuts.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

namespace ballmesh::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

K::Point_3 point(const Vec3& p) { return {p.x, p.y, p.z}; }

}  // namespace

bool triangles_meet(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1, const Vec3& b2) {
  return CGAL::do_intersect(K::Triangle_3(point(a0), point(a1), point(a2)), K::Triangle_3(point(b0), point(b1), point(b2)));
}

bool segment_meets_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  return CGAL::do_intersect(K::Segment_3(point(p), point(q)), K::Triangle_3(point(a), point(b), point(c)));
}

}  // namespace ballmesh::detail
