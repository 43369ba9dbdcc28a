// SPDX-License-Identifier: GPL-3.0-or-later
// Proven bounds on how far a triangle strays from the union's boundary.
#pragma once

#include "detail/ball_grid.h"
#include "detail/geometry.h"

namespace ballmesh::detail {

// Whether every point of triangle (a, b, c) is within `bound` of the union's boundary, with
// its corners on it. The distance is 1-Lipschitz, so at a sub-triangle's centroid g it bounds
// the whole sub-triangle once the sub-triangle's radius (the farthest corner from g) is added;
// sub-triangles whose bound is too large are split in four, down to a depth of six. `worst`
// is raised to the largest bound used when the answer is yes.
bool triangle_within(const BallGrid& grid, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& normal,
                     double bound, double& worst);

}  // namespace ballmesh::detail
