// SPDX-License-Identifier: GPL-3.0-or-later
// Triangles of a changing mesh in a uniform grid of their bounding boxes, to find those a new
// triangle might cut through.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "detail/geometry.h"

namespace ballmesh::detail {

class TriangleGrid {
 public:
  TriangleGrid(const std::vector<Vec3>& positions, double cell);

  void insert(std::uint32_t t, const std::array<std::uint32_t, 3>& f);
  void remove(std::uint32_t t);
  // Whether triangle (a, b, c) of corners `f` cuts through a triangle in the grid other than
  // those `skip` marks (exact predicates). Triangles sharing a corner with it count when the
  // edge of one opposite that corner passes through the other; those sharing an edge do not.
  bool cuts(const std::array<std::uint32_t, 3>& f, const std::vector<char>& skip);

 private:
  struct Box {
    long lo[3], hi[3];
  };
  Box box_of(const std::array<std::uint32_t, 3>& f) const;
  long key(long x, long y, long z) const { return (x * 2097152L + y) * 2097152L + z; }

  const std::vector<Vec3>& P_;
  double cell_;
  std::unordered_map<long, std::vector<std::uint32_t>> cells_;
  std::vector<Box> boxes_;
  std::vector<std::array<std::uint32_t, 3>> corners_;
  std::vector<char> present_;
  std::vector<std::uint32_t> seen_;
  std::uint32_t query_ = 0;
};

}  // namespace ballmesh::detail
