// SPDX-License-Identifier: GPL-3.0-or-later
// A uniform grid over points and one over balls, for the nearest-sample, points-in-a-ball
// and deepest-ball queries of surface_balls(). Cells are keyed in a sorted table, so queries
// visit points in index order within a cell and results never depend on hashing.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace ballmesh::importers::surface {

using Point3 = std::array<double, 3>;

inline double distance2(const double* a, const double* b) {
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return x * x + y * y + z * z;
}

// Integer cell coordinates packed in 64 bits (21 bits each, offset).
class CellKeys {
 public:
  CellKeys() = default;
  CellKeys(const Point3& lo, double cell) : lo_(lo), cell_(cell) {}
  double cell() const noexcept { return cell_; }
  std::int64_t coord(double v, int axis) const noexcept {
    const double c = std::floor((v - lo_[std::size_t(axis)]) / cell_);
    return std::int64_t(std::clamp(c, -1.0e6, 1.0e6));
  }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) noexcept {
    constexpr std::int64_t off = 1 << 20;
    return (std::uint64_t(x + off) << 42) | (std::uint64_t(y + off) << 21) | std::uint64_t(z + off);
  }

 private:
  Point3 lo_{};
  double cell_ = 1;
};

// Points (3 doubles each, owned by the caller) bucketed by cell.
class PointGrid {
 public:
  // `cell` > 0: the cell's edge.
  PointGrid(const std::vector<double>& points, double cell) : points_(&points) {
    Point3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL};
    for (std::size_t i = 0; i < points.size(); ++i) lo[i % 3] = std::min(lo[i % 3], points[i]);
    keys_ = CellKeys(lo, cell);
    const std::size_t n = points.size() / 3;
    entries_.reserve(n);
    for (std::size_t i = 0; i < n; ++i) entries_.push_back({key_of(&points[3 * i]), std::uint32_t(i)});
    std::sort(entries_.begin(), entries_.end());
  }

  // Calls visit(i) for every point within `radius` of p, by cell then index.
  template <typename Visit>
  void within(const double* p, double radius, Visit&& visit) const {
    const double r2 = radius * radius;
    for_cells(p, radius, [&](std::size_t begin, std::size_t end) {
      for (std::size_t e = begin; e < end; ++e) {
        const std::uint32_t i = entries_[e].index;
        if (distance2(p, &(*points_)[3 * std::size_t(i)]) <= r2) visit(i);
      }
    });
  }

  // The nearest point's index and squared distance; index -1 when the grid is empty. The
  // lower index wins a tie.
  std::pair<std::int64_t, double> nearest(const double* p, std::int64_t exclude = -1) const {
    std::int64_t best = -1;
    double best2 = std::numeric_limits<double>::infinity();
    if (entries_.size() <= (exclude >= 0 ? 1u : 0u)) return {best, best2};
    const double c = keys_.cell();
    for (int ring = 0;; ++ring) {
      // Every point within ring·c of p lies in the cells of ring `ring` or below.
      const double reach = ring * c;
      scan_ring(p, ring, [&](std::size_t begin, std::size_t end) {
        for (std::size_t e = begin; e < end; ++e) {
          const std::uint32_t i = entries_[e].index;
          if (i == exclude) continue;
          const double d2 = distance2(p, &(*points_)[3 * std::size_t(i)]);
          if (d2 < best2 || (d2 == best2 && i < best)) {
            best2 = d2;
            best = i;
          }
        }
      });
      if (best >= 0 && std::sqrt(best2) <= reach) return {best, best2};
      if (ring > 64 && best < 0) {  // far from every point: scan everything
        for (const Entry& e : entries_) {
          if (e.index == exclude) continue;
          const double d2 = distance2(p, &(*points_)[3 * std::size_t(e.index)]);
          if (d2 < best2 || (d2 == best2 && e.index < best)) {
            best2 = d2;
            best = e.index;
          }
        }
        return {best, best2};
      }
    }
  }

 private:
  struct Entry {
    std::uint64_t key;
    std::uint32_t index;
    bool operator<(const Entry& o) const noexcept { return key < o.key || (key == o.key && index < o.index); }
  };

  std::uint64_t key_of(const double* p) const noexcept {
    return CellKeys::key(keys_.coord(p[0], 0), keys_.coord(p[1], 1), keys_.coord(p[2], 2));
  }

  void cell_range(std::int64_t x, std::int64_t y, std::int64_t z, std::size_t& begin, std::size_t& end) const {
    const std::uint64_t k = CellKeys::key(x, y, z);
    const auto lo = std::lower_bound(entries_.begin(), entries_.end(), Entry{k, 0});
    auto hi = lo;
    while (hi != entries_.end() && hi->key == k) ++hi;
    begin = std::size_t(lo - entries_.begin());
    end = std::size_t(hi - entries_.begin());
  }

  template <typename Range>
  void for_cells(const double* p, double radius, Range&& range) const {
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = keys_.coord(p[a] - radius, a);
      hi[a] = keys_.coord(p[a] + radius, a);
    }
    // A query wider than the grid has points (a cover's large slack): every entry at once, in
    // the same order as cell by cell (keys ascend with x, then y, then z).
    const double cells = double(hi[0] - lo[0] + 1) * double(hi[1] - lo[1] + 1) * double(hi[2] - lo[2] + 1);
    if (cells > double(entries_.size())) {
      if (!entries_.empty()) range(std::size_t(0), entries_.size());
      return;
    }
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
          std::size_t b, e;
          cell_range(x, y, z, b, e);
          if (b < e) range(b, e);
        }
  }

  // The cells at Chebyshev distance `ring` from p's cell.
  template <typename Range>
  void scan_ring(const double* p, int ring, Range&& range) const {
    const std::int64_t cx = keys_.coord(p[0], 0), cy = keys_.coord(p[1], 1), cz = keys_.coord(p[2], 2);
    for (std::int64_t x = cx - ring; x <= cx + ring; ++x)
      for (std::int64_t y = cy - ring; y <= cy + ring; ++y)
        for (std::int64_t z = cz - ring; z <= cz + ring; ++z) {
          if (std::max({std::abs(x - cx), std::abs(y - cy), std::abs(z - cz)}) != ring) continue;
          std::size_t b, e;
          cell_range(x, y, z, b, e);
          if (b < e) range(b, e);
        }
  }

  const std::vector<double>* points_;
  CellKeys keys_;
  std::vector<Entry> entries_;
};

// Balls (4 doubles each, owned by the caller) listed in every cell their box meets; balls
// wider than 8 cells are kept apart and checked by every query.
class BallGrid {
 public:
  BallGrid(const std::vector<double>& xyzr, double cell) : balls_(&xyzr) {
    Point3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL};
    const std::size_t n = xyzr.size() / 4;
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) lo[std::size_t(a)] = std::min(lo[std::size_t(a)], xyzr[4 * i + std::size_t(a)] - xyzr[4 * i + 3]);
    keys_ = CellKeys(lo, cell);
    for (std::size_t i = 0; i < n; ++i) {
      const double* b = &xyzr[4 * i];
      std::int64_t l[3], h[3];
      for (int a = 0; a < 3; ++a) {
        l[a] = keys_.coord(b[a] - b[3], a);
        h[a] = keys_.coord(b[a] + b[3], a);
      }
      if (h[0] - l[0] > 8 || h[1] - l[1] > 8 || h[2] - l[2] > 8) {
        wide_.push_back(std::uint32_t(i));
        continue;
      }
      for (std::int64_t x = l[0]; x <= h[0]; ++x)
        for (std::int64_t y = l[1]; y <= h[1]; ++y)
          for (std::int64_t z = l[2]; z <= h[2]; ++z) entries_.push_back({CellKeys::key(x, y, z), std::uint32_t(i)});
    }
    std::sort(entries_.begin(), entries_.end());
  }

  // Calls visit(i) for every ball whose box holds p (a superset of the balls holding p).
  template <typename Visit>
  void around(const double* p, Visit&& visit) const {
    const std::uint64_t k = CellKeys::key(keys_.coord(p[0], 0), keys_.coord(p[1], 1), keys_.coord(p[2], 2));
    for (auto it = std::lower_bound(entries_.begin(), entries_.end(), Entry{k, 0}); it != entries_.end() && it->key == k; ++it)
      visit(it->index);
    for (const std::uint32_t i : wide_) visit(i);
  }

  // The ball that holds p deepest (largest r - |p - c|) among those `allowed` says yes to,
  // and that depth; -1 when none holds p.
  template <typename Allowed>
  std::pair<std::int64_t, double> deepest(const double* p, Allowed&& allowed) const {
    std::int64_t best = -1;
    double best_depth = 0;
    around(p, [&](std::uint32_t i) {
      if (!allowed(i)) return;
      const double* b = &(*balls_)[4 * std::size_t(i)];
      const double depth = b[3] - std::sqrt(distance2(p, b));
      if (depth > best_depth || (depth == best_depth && best >= 0 && i < best)) {
        best_depth = depth;
        best = i;
      }
    });
    return {best, best_depth};
  }

 private:
  struct Entry {
    std::uint64_t key;
    std::uint32_t index;
    bool operator<(const Entry& o) const noexcept { return key < o.key || (key == o.key && index < o.index); }
  };
  const std::vector<double>* balls_;
  CellKeys keys_;
  std::vector<Entry> entries_;
  std::vector<std::uint32_t> wide_;
};

}  // namespace ballmesh::importers::surface
