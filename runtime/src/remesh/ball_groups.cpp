// SPDX-License-Identifier: GPL-3.0-or-later
// Groups of balls that may meet: a grid of cells as wide as the widest ball, each ball
// compared with the balls of the 27 cells around its own, and a union-find.
#include "remesh/ball_groups.h"

#include <algorithm>
#include <cmath>

namespace ballmesh::detail {
namespace {

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

void unite(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a == b) return;
  if (a < b) parent[b] = a;
  else parent[a] = b;
}

constexpr int kCellBits = 21;  // per axis in a 64-bit key, with 1 bit to spare
constexpr std::int64_t kCellsPerAxis = (std::int64_t(1) << kCellBits) - 2;

}  // namespace

std::uint32_t group_meeting_balls(const std::vector<double>& xyzr, const std::vector<std::uint32_t>& ids,
                                  GroupingScratch& scratch, std::vector<std::uint32_t>& label) {
  const std::size_t m = ids.size();
  label.assign(m, 0);
  if (m == 0) return 0;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, rmax = 0;
  for (const std::uint32_t i : ids) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], xyzr[4 * i + k]);
      hi[k] = std::max(hi[k], xyzr[4 * i + k]);
    }
    rmax = std::max(rmax, xyzr[4 * i + 3]);
  }
  // Cells at least a diameter wide (so balls that meet are in neighbouring cells), and
  // coarser when the box would need more cells than a key holds.
  double cell = 2.0 * rmax * (1.0 + 1e-6);
  for (int k = 0; k < 3; ++k) cell = std::max(cell, (hi[k] - lo[k]) / double(kCellsPerAxis));
  if (!(cell > 0)) cell = 1.0;  // every centre in one point: one cell
  auto coord = [&](std::uint32_t i, int k) {
    return std::clamp(std::int64_t(std::floor((xyzr[4 * i + k] - lo[k]) / cell)), std::int64_t(0), kCellsPerAxis);
  };
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(z) << (2 * kCellBits)) | (std::uint64_t(y) << kCellBits) | std::uint64_t(x);
  };
  // Sorted by cell, z then y then x: the three cells x - 1 .. x + 1 of a row are one range.
  std::vector<std::uint64_t>& keys = scratch.keys;
  keys.resize(m);
  for (std::uint32_t k = 0; k < m; ++k) keys[k] = key(coord(ids[k], 0), coord(ids[k], 1), coord(ids[k], 2));
  std::vector<std::uint32_t>& parent = scratch.parent;
  parent.resize(m);
  for (std::uint32_t k = 0; k < m; ++k) parent[k] = k;
  // Positions sorted by key.
  std::vector<std::uint32_t>& order = scratch.order;
  order.resize(m);
  for (std::uint32_t k = 0; k < m; ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return keys[a] != keys[b] ? keys[a] < keys[b] : a < b; });
  std::vector<std::uint64_t>& sorted = scratch.sorted;
  sorted.resize(m);
  for (std::size_t x = 0; x < m; ++x) sorted[x] = keys[order[x]];
  for (std::size_t x = 0; x < m; ++x) {
    const std::uint32_t p = order[x];
    const std::uint32_t i = ids[p];
    const std::int64_t cx = coord(i, 0), cy = coord(i, 1), cz = coord(i, 2);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t y = cy + dy, z = cz + dz;
        if (y < 0 || z < 0 || y > kCellsPerAxis || z > kCellsPerAxis) continue;
        const std::uint64_t first = key(std::max<std::int64_t>(cx - 1, 0), y, z);
        const std::uint64_t last = key(std::min<std::int64_t>(cx + 1, kCellsPerAxis), y, z);
        auto it = std::lower_bound(sorted.begin(), sorted.end(), first);
        for (; it != sorted.end() && *it <= last; ++it) {
          const std::size_t w = std::size_t(it - sorted.begin());
          if (w <= x) continue;  // each pair once, from its earlier ball in the sorted order
          const std::uint32_t q = order[w];
          // Balls already joined need no test: in a dense union most pairs are.
          if (find(parent, p) != find(parent, q) && may_meet(&xyzr[4 * i], &xyzr[4 * ids[q]])) unite(parent, p, q);
        }
      }
  }
  // Numbered by first ball.
  std::uint32_t groups = 0;
  std::vector<std::uint32_t>& number = scratch.number;
  number.assign(m, 0xFFFFFFFFu);
  for (std::uint32_t k = 0; k < m; ++k) {
    const std::uint32_t root = find(parent, k);
    if (number[root] == 0xFFFFFFFFu) number[root] = groups++;
    label[k] = number[root];
  }
  return groups;
}

bool groups_may_meet(const std::vector<double>& xyzr, const std::vector<std::uint32_t>& a, const BallSphere& sa,
                     const std::vector<std::uint32_t>& b, const BallSphere& sb, GroupingScratch& scratch) {
  // A ball of `a` can meet a ball of `b` only if it reaches into b's sphere, and the other way.
  auto reaching = [&](const std::vector<std::uint32_t>& from, const BallSphere& into, std::vector<std::uint32_t>& out) {
    out.clear();
    for (const std::uint32_t i : from) {
      const double* p = &xyzr[4 * i];
      const double dx = p[0] - into.centre[0], dy = p[1] - into.centre[1], dz = p[2] - into.centre[2];
      const double reach = (into.reach + p[3]) * (1.0 + 1e-6);
      if (dx * dx + dy * dy + dz * dz <= reach * reach) out.push_back(i);
    }
  };
  std::vector<std::uint32_t>& near_a = scratch.near_a;
  std::vector<std::uint32_t>& near_b = scratch.near_b;
  reaching(a, sb, near_a);
  if (near_a.empty()) return false;
  reaching(b, sa, near_b);
  if (near_b.empty()) return false;
  // The balls of b by x; each ball of a compared with those within reach along x.
  std::sort(near_b.begin(), near_b.end(), [&](std::uint32_t x, std::uint32_t y) {
    return xyzr[4 * std::size_t(x)] != xyzr[4 * std::size_t(y)] ? xyzr[4 * std::size_t(x)] < xyzr[4 * std::size_t(y)]
                                                                 : x < y;
  });
  double rmax = 0;
  for (const std::uint32_t j : near_b) rmax = std::max(rmax, xyzr[4 * std::size_t(j) + 3]);
  for (const std::uint32_t i : near_a) {
    const double* p = &xyzr[4 * std::size_t(i)];
    const double reach = (p[3] + rmax) * (1.0 + 1e-6);
    auto it = std::lower_bound(near_b.begin(), near_b.end(), p[0] - reach,
                               [&](std::uint32_t j, double x) { return xyzr[4 * std::size_t(j)] < x; });
    for (; it != near_b.end() && xyzr[4 * std::size_t(*it)] <= p[0] + reach; ++it)
      if (may_meet(p, &xyzr[4 * std::size_t(*it)])) return true;
  }
  return false;
}

void overlapping_spheres(const std::vector<BallSphere>& spheres, std::vector<std::uint32_t>& order,
                         std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  pairs.clear();
  const std::size_t m = spheres.size();
  order.resize(m);
  for (std::uint32_t k = 0; k < m; ++k) order[k] = k;
  // Swept along x: a sphere can overlap only those starting before it ends. The intervals
  // carry the same margin as the test below (balls that may_meet lie in spheres within it).
  auto padded = [&](std::uint32_t k) { return spheres[k].reach * (1.0 + 1e-6); };
  auto start = [&](std::uint32_t k) { return spheres[k].centre[0] - padded(k); };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return start(a) != start(b) ? start(a) < start(b) : a < b;
  });
  for (std::size_t x = 0; x < m; ++x) {
    const BallSphere& s = spheres[order[x]];
    const double end = s.centre[0] + padded(order[x]);
    for (std::size_t y = x + 1; y < m && start(order[y]) <= end; ++y) {
      const BallSphere& t = spheres[order[y]];
      const double dx = s.centre[0] - t.centre[0], dy = s.centre[1] - t.centre[1], dz = s.centre[2] - t.centre[2];
      const double reach = (s.reach + t.reach) * (1.0 + 1e-6);
      if (dx * dx + dy * dy + dz * dz <= reach * reach)
        pairs.emplace_back(std::min(order[x], order[y]), std::max(order[x], order[y]));
    }
  }
  std::sort(pairs.begin(), pairs.end());
}

}  // namespace ballmesh::detail
