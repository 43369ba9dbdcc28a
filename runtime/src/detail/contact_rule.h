// SPDX-License-Identifier: GPL-3.0-or-later
// The contact rule shared by build_mesh, union_topology and validate_mesh: every radius is
// shrunk by this relative amount first, so balls that only touch (tangent, or meeting in a
// circle of radius below about 4.5e-5·sqrt(r_i·r_j)) do not connect and the boundary never
// pinches. And balls that are one ball at that scale (circumballs of cospherical points
// computed from different corners, mirror-symmetric inputs, copies a rounding step apart)
// are made exactly equal, so the triangulation hides the copies instead of building
// boundary between spheres 1e-11 apart, which double precision cannot place.
#pragma once

#include <cstdint>
#include <vector>

#include "detail/geometry.h"

namespace ballmesh::detail {

inline constexpr double kContactShrink = 1e-9;

// Near-duplicates: centre coordinates and radius within this fraction of the radius of a
// lower-indexed ball. The union moves by no more than the shrink above moves it.
inline constexpr double kNearDuplicate = 1e-9;

// Sets each ball that is a near-duplicate of a lower-indexed ball to the lowest such ball,
// in index order, so the result does not depend on storage order. Returns how many changed.
std::uint32_t snap_near_duplicates(std::vector<Ball>& balls);

// Both rules, on balls in the working frame.
inline void apply_contact_rule(std::vector<Ball>& balls) {
  snap_near_duplicates(balls);
  for (Ball& b : balls) b.r *= 1.0 - kContactShrink;
}

}  // namespace ballmesh::detail
