// SPDX-License-Identifier: GPL-3.0-or-later
#include "simplify/triangle_grid.h"

#include <algorithm>
#include <cmath>

#include "detail/triangle_cuts.h"

namespace ballmesh::detail {

TriangleGrid::TriangleGrid(const std::vector<Vec3>& positions, double cell) : P_(positions), cell_(cell) {}

TriangleGrid::Box TriangleGrid::box_of(const std::array<std::uint32_t, 3>& f) const {
  Box b;
  for (int k = 0; k < 3; ++k) {
    const double lo = std::min({P_[f[0]][k], P_[f[1]][k], P_[f[2]][k]});
    const double hi = std::max({P_[f[0]][k], P_[f[1]][k], P_[f[2]][k]});
    // Offset so that keys stay positive in the 21 bits each axis gets.
    b.lo[k] = long(std::floor(lo / cell_)) + 1048576L;
    b.hi[k] = long(std::floor(hi / cell_)) + 1048576L;
  }
  return b;
}

void TriangleGrid::insert(std::uint32_t t, const std::array<std::uint32_t, 3>& f) {
  if (t >= boxes_.size()) {
    boxes_.resize(t + 1);
    corners_.resize(t + 1);
    present_.resize(t + 1, 0);
    seen_.resize(t + 1, 0);
  }
  if (present_[t]) remove(t);
  const Box b = box_of(f);
  boxes_[t] = b;
  corners_[t] = f;
  present_[t] = 1;
  for (long x = b.lo[0]; x <= b.hi[0]; ++x)
    for (long y = b.lo[1]; y <= b.hi[1]; ++y)
      for (long z = b.lo[2]; z <= b.hi[2]; ++z) cells_[key(x, y, z)].push_back(t);
}

void TriangleGrid::remove(std::uint32_t t) {
  if (t >= present_.size() || !present_[t]) return;
  const Box& b = boxes_[t];
  for (long x = b.lo[0]; x <= b.hi[0]; ++x)
    for (long y = b.lo[1]; y <= b.hi[1]; ++y)
      for (long z = b.lo[2]; z <= b.hi[2]; ++z) {
        auto it = cells_.find(key(x, y, z));
        if (it == cells_.end()) continue;
        auto& list = it->second;
        list.erase(std::find(list.begin(), list.end(), t));
        if (list.empty()) cells_.erase(it);
      }
  present_[t] = 0;
}

bool TriangleGrid::cuts(const std::array<std::uint32_t, 3>& f, const std::vector<char>& skip) {
  const Box b = box_of(f);
  if (++query_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0);
    query_ = 1;
  }
  for (long x = b.lo[0]; x <= b.hi[0]; ++x)
    for (long y = b.lo[1]; y <= b.hi[1]; ++y)
      for (long z = b.lo[2]; z <= b.hi[2]; ++z) {
        auto it = cells_.find(key(x, y, z));
        if (it == cells_.end()) continue;
        for (const std::uint32_t t : it->second) {
          if (seen_[t] == query_ || (t < skip.size() && skip[t])) continue;
          seen_[t] = query_;
          const auto& g = corners_[t];
          int shared = 0, fi = -1, gi = -1;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
              if (f[std::size_t(i)] == g[std::size_t(j)]) {
                ++shared;
                fi = i;
                gi = j;
              }
          if (shared >= 2) continue;
          const Vec3 &f0 = P_[f[0]], &f1 = P_[f[1]], &f2 = P_[f[2]], &g0 = P_[g[0]], &g1 = P_[g[1]], &g2 = P_[g[2]];
          if (shared == 0) {
            if (triangles_meet(f0, f1, f2, g0, g1, g2)) return true;
            continue;
          }
          // One shared corner: in general position they cut through each other exactly when
          // an edge of one, opposite the shared corner, meets the other (the cut starts at the
          // corner and leaves one of them through such an edge; leaving through an edge at the
          // corner would put that edge in the other's plane, which the final check catches).
          const Vec3 &fa = P_[f[std::size_t((fi + 1) % 3)]], &fb = P_[f[std::size_t((fi + 2) % 3)]];
          const Vec3 &ga = P_[g[std::size_t((gi + 1) % 3)]], &gb = P_[g[std::size_t((gi + 2) % 3)]];
          if (segment_meets_triangle(fa, fb, g0, g1, g2) || segment_meets_triangle(ga, gb, f0, f1, f2)) return true;
        }
      }
  return false;
}

}  // namespace ballmesh::detail
