// SPDX-License-Identifier: GPL-3.0-or-later
// Exact queries on a union of balls through uniform grids of their centres: signed
// distance (exact outside), point in union, how far a ray stays inside.
#pragma once

#include <cstdint>
#include <type_traits>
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
  // Whether p is strictly inside some ball (signed_distance(p) < 0), stopping at the first.
  bool inside(const Vec3& p) const;
  // How far the ray p + t·d (unit d) stays inside the union, looked at up to `limit` (finite;
  // the result is at most `limit`).
  double exit_distance(const Vec3& p, const Vec3& d, double limit) const;
  // An upper bound on the distance from p (inside) to the boundary: along `normal`, to the
  // exposed points of the circles where ball `ball` meets the balls containing p, then, on
  // the spheres passing nearer than that, their exposed points nearest p and those of the
  // circles where two of them meet (exposed: covered by no ball deeper than 1e-6 of its
  // radius, so that a ball's twin a float rounding away does not hide its arcs), and where
  // such a circle's nearest point is covered, the exposed points where a third sphere cuts
  // it: so the exact distance, but for floating point, that depth, and points with more than
  // 16 spheres passing within the first bound (the 16 nearest are looked at).
  // A first bound at most `enough` is returned as it is, without that last stage (the
  // validator asks for exactness only where a point may come near its threshold: the stage
  // costs most where balls crowd, 18% more check time on polar balls otherwise).
  double inside_distance_bound(const Vec3& p, const Vec3& normal, std::uint32_t ball, double enough = 0) const;
  // The distance from p (inside) to the boundary when it is below `cap` (finite), found as
  // the last stage of inside_distance_bound does from `known` (a distance to a boundary
  // point already found, such as an exit along a ray; may be >= cap); HUGE_VAL when no
  // boundary point is nearer than `cap`. Its cost stays that of the balls within cap.
  double inside_distance_below(const Vec3& p, double known, double cap) const;
  // Whether q is inside a ball other than `a` and `b`, deeper than `depth` of its radius.
  bool covered_except(const Vec3& q, std::uint32_t a, std::uint32_t b, double depth = 1e-12) const;
  // The same with three balls left out (for a point where three spheres meet).
  bool covered_except_three(const Vec3& q, std::uint32_t a, std::uint32_t b, std::uint32_t c, double depth) const;

  // Calls f(i) for every ball i that may come within `margin` of p: at least every ball with
  // |p - c_i| <= r_i + margin, and some farther ones. f may return bool: false stops.
  template <typename F>
  void for_within(const Vec3& p, double margin, F&& f) const {
    for (const Level& level : levels_)
      if (!level.for_box(p, 1.01 * level.rmax + margin, f)) return;
  }
  const std::vector<Ball>& balls() const { return balls_; }

 private:
  // Balls of similar radii share a grid with cells of their largest diameter: one huge ball
  // (a polar ball at the core of a shape) then does not make every query scan every ball.
  struct Level {
    double rmax = 0, size = 1;
    Vec3 lo{0.0};                   // the grid's origin (all centres' lower corner)
    Vec3 box_lo{0.0}, box_hi{0.0};  // this level's centres
    long dims[3] = {1, 1, 1};
    // Non-empty cells in key order (x, then y, then z), their balls in `ids` from start[k].
    std::vector<long> keys;
    std::vector<std::uint32_t> start, ids;
    std::unordered_map<long, std::uint32_t> slot;  // key -> index in `keys`

    void cell(const Vec3& p, long out[3]) const;
    long key(long x, long y, long z) const { return (x * dims[1] + y) * dims[2] + z; }
    // f(i) for the balls in the cells that the box p ± reach touches, cell by cell in key
    // order; false when f stopped. A box with more cells than the level has non-empty ones
    // walks those instead: the same cells in the same order, without the empty lookups.
    template <typename F>
    bool for_box(const Vec3& p, double reach, F& f) const {
      long i0[3], i1[3];
      cell(p - Vec3(reach), i0);
      cell(p + Vec3(reach), i1);
      auto visit = [&](std::uint32_t k) {
        for (std::uint32_t j = start[k]; j < start[k + 1]; ++j) {
          if constexpr (std::is_same_v<decltype(f(ids[j])), bool>) {
            if (!f(ids[j])) return false;
          } else {
            f(ids[j]);
          }
        }
        return true;
      };
      const double box_cells = double(i1[0] - i0[0] + 1) * double(i1[1] - i0[1] + 1) * double(i1[2] - i0[2] + 1);
      if (box_cells > double(keys.size())) {
        for (std::uint32_t k = 0; k < keys.size(); ++k) {
          const long x = keys[k] / (dims[1] * dims[2]), y = keys[k] / dims[2] % dims[1], z = keys[k] % dims[2];
          if (x < i0[0] || x > i1[0] || y < i0[1] || y > i1[1] || z < i0[2] || z > i1[2]) continue;
          if (!visit(k)) return false;
        }
        return true;
      }
      for (long x = i0[0]; x <= i1[0]; ++x)
        for (long y = i0[1]; y <= i1[1]; ++y)
          for (long z = i0[2]; z <= i1[2]; ++z) {
            const auto it = slot.find(key(x, y, z));
            if (it != slot.end() && !visit(it->second)) return false;
          }
      return true;
    }
  };
  // The last stage of the inside bounds: `best` lowered to the nearest exposed point of the
  // spheres passing within it, of their circles and where a third sphere cuts those.
  double nearer_boundary(const Vec3& p, double best) const;

  const std::vector<Ball>& balls_;
  double span_ = 0;            // the centres' bounding-box diagonal
  std::vector<Level> levels_;  // largest radii first
};

}  // namespace ballmesh::detail
