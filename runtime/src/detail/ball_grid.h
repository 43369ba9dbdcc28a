// SPDX-License-Identifier: GPL-3.0-or-later
// Exact queries on a union of balls through a uniform grid of their centres: signed
// distance (exact outside), point in union, how far a ray stays inside.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "detail/geometry.h"

namespace ballmesh::detail {

class BallGrid {
 public:
  explicit BallGrid(const std::vector<Ball>& balls);

  // min_i |p - c_i| - r_i: the distance to the union's boundary outside it; inside, minus the
  // depth in the deepest ball (a lower bound on the distance).
  double signed_distance(const Vec3& p) const;
  bool inside(const Vec3& p) const { return signed_distance(p) < 0; }
  // How far the ray p + t·d (unit d) stays inside the union, looked at up to `limit` (finite;
  // the result is at most `limit`).
  double exit_distance(const Vec3& p, const Vec3& d, double limit) const;
  // An upper bound on the distance from p (inside) to the boundary: along `normal`, and to
  // the exposed points of the circles where ball `ball` meets the balls containing p.
  double inside_distance_bound(const Vec3& p, const Vec3& normal, std::uint32_t ball) const;
  // Whether q is strictly inside a ball other than `a` and `b`.
  bool covered_except(const Vec3& q, std::uint32_t a, std::uint32_t b) const;

  template <typename F>
  void for_near(const Vec3& p, double reach, F&& f) const {
    long i0[3], i1[3];
    cell(p - Vec3(reach), i0);
    cell(p + Vec3(reach), i1);
    for (long x = i0[0]; x <= i1[0]; ++x)
      for (long y = i0[1]; y <= i1[1]; ++y)
        for (long z = i0[2]; z <= i1[2]; ++z) {
          const auto it = cells_.find(key(x, y, z));
          if (it == cells_.end()) continue;
          for (const std::uint32_t i : it->second) f(i);
        }
  }
  const std::vector<Ball>& balls() const { return balls_; }
  double max_radius() const { return rmax_; }

 private:
  void cell(const Vec3& p, long out[3]) const;
  long key(long x, long y, long z) const { return (x * dims_[1] + y) * dims_[2] + z; }
  const std::vector<Ball>& balls_;
  Vec3 lo_;
  double size_ = 1, rmax_ = 0;
  long dims_[3] = {1, 1, 1};
  std::unordered_map<long, std::vector<std::uint32_t>> cells_;
};

}  // namespace ballmesh::detail
