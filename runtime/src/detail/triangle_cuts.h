// SPDX-License-Identifier: GPL-3.0-or-later
// Exact intersection tests between triangles and segments (CGAL's filtered predicates), for
// stages outside runtime/src/cgal/.
#pragma once

#include "detail/geometry.h"

namespace ballmesh::detail {

// Whether the closed triangles (a0, a1, a2) and (b0, b1, b2) meet.
bool triangles_meet(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1, const Vec3& b2);
// Whether the closed segment (p, q) meets the closed triangle (a, b, c).
bool segment_meets_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace ballmesh::detail
