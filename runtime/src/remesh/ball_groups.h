// SPDX-License-Identifier: GPL-3.0-or-later
// Groups of balls that may meet, for the Remesher: no ball of one group meets a ball of
// another, so each group's mesh is built and kept on its own (DESIGN.md §8).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ballmesh::detail {

// Whether two balls (x, y, z, r) may meet: centres closer than (r_a + r_b)(1 + 1e-6). A
// superset of the pairs the build connects (it shrinks every radius first, the contact
// rule), with room for the rounding of the distance: balls this keeps apart do not meet.
inline bool may_meet(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  const double reach = (a[3] + b[3]) * (1.0 + 1e-6);
  return dx * dx + dy * dy + dz * dz <= reach * reach;
}

// Buffers kept from one call to the next.
struct GroupingScratch {
  std::vector<std::uint64_t> keys, sorted;  // each ball's grid cell; the same sorted
  std::vector<std::uint32_t> order;         // positions by cell
  std::vector<std::uint32_t> parent;        // union-find over positions
  std::vector<std::uint32_t> number;        // group number of each root
  std::vector<std::uint32_t> near_a, near_b;  // groups_may_meet's
};

// The groups of the balls `ids` (indices into `xyzr`, 4 doubles per ball) under may_meet,
// closed transitively: label[k] is the group of ids[k], numbered 0, 1, ... in the order of
// their first ball in `ids`. Returns the number of groups. Independent of threads.
std::uint32_t group_meeting_balls(const std::vector<double>& xyzr, const std::vector<std::uint32_t>& ids,
                                  GroupingScratch& scratch, std::vector<std::uint32_t>& label);

// A bounding sphere of a set of balls: every ball lies within `reach` of `centre`.
struct BallSphere {
  double centre[3] = {0, 0, 0};
  double reach = 0;
};

// Whether some ball of `a` may meet some ball of `b` (both index lists into `xyzr`), given
// spheres bounding each: only the balls reaching into the other's sphere are compared, each
// with those within reach of it along x.
bool groups_may_meet(const std::vector<double>& xyzr, const std::vector<std::uint32_t>& a, const BallSphere& sa,
                     const std::vector<std::uint32_t>& b, const BallSphere& sb, GroupingScratch& scratch);

// The pairs (i, j), i < j, of spheres that overlap, in order of i then j.
void overlapping_spheres(const std::vector<BallSphere>& spheres, std::vector<std::uint32_t>& order,
                         std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs);

}  // namespace ballmesh::detail
