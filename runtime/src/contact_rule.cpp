// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/contact_rule.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ballmesh::detail {

std::uint32_t snap_near_duplicates(std::vector<Ball>& balls) {
  const std::size_t n = balls.size();
  if (n < 2) return 0;
  double rmax = 0;
  for (const Ball& b : balls) rmax = std::max(rmax, b.r);
  // Cells 32 times the widest search box: a box nearly always lies in its ball's own cell,
  // and cells are still far smaller than any two distinct balls are apart, so a cell holds
  // one ball unless it holds copies. Balls sorted by cell: a cell's balls are contiguous.
  const double cell = std::max(64 * kNearDuplicate * rmax, 1e-300);
  auto index = [&](double v) { return std::int64_t(std::clamp(std::floor(v / cell), -4e18, 4e18)); };
  // Sorted by a hash of the cell (cheaper to sort than the cell itself): a cell's balls are
  // contiguous, mixed at worst with another cell's of the same hash, which the scan skips.
  auto hash = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    std::uint64_t h = 1469598103934665603ull;
    for (const std::int64_t v : {x, y, z}) h = (h ^ std::uint64_t(v)) * 1099511628211ull;
    return h ^ (h >> 29);
  };
  struct Key {
    std::uint64_t cell;
    std::uint32_t ball;
    bool operator<(const Key& o) const { return cell != o.cell ? cell < o.cell : ball < o.ball; }
  };
  std::vector<Key> keys(n);
  for (std::uint32_t i = 0; i < n; ++i)
    keys[i] = {hash(index(balls[i].c.x), index(balls[i].c.y), index(balls[i].c.z)), i};
  std::sort(keys.begin(), keys.end());
  std::vector<std::uint32_t> position(n);  // of each ball in `keys`
  for (std::size_t k = 0; k < n; ++k) position[keys[k].ball] = std::uint32_t(k);

  // Pairs (earlier, later) where the later ball is within the earlier's reach, found from
  // the earlier ball's search box. A later ball near an earlier one has nearly its radius,
  // so twice the earlier ball's reach covers every match.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  auto try_range = [&](std::size_t from, std::size_t to, std::uint32_t i) {
    const Ball& b = balls[i];
    const double reach = kNearDuplicate * b.r;
    for (std::size_t k = from; k < to; ++k) {
      const std::uint32_t j = keys[k].ball;
      if (j <= i) continue;
      const Ball& o = balls[j];
      if (std::fabs(o.c.x - b.c.x) <= reach && std::fabs(o.c.y - b.c.y) <= reach && std::fabs(o.c.z - b.c.z) <= reach &&
          std::fabs(o.r - b.r) <= reach)
        pairs.emplace_back(j, i);  // (later, earlier): sorted, later balls come in index order
    }
  };
  for (std::uint32_t i = 0; i < n; ++i) {
    const Ball& b = balls[i];
    const double box = 2 * kNearDuplicate * b.r;
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = index(b.c[a] - box);
      hi[a] = index(b.c[a] + box);
    }
    const std::uint64_t own = keys[position[i]].cell;
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
          const std::uint64_t h = hash(x, y, z);
          std::size_t from, to;
          if (h == own) {  // its own cell (or one sharing its hash): its neighbours in `keys`
            from = position[i];
            while (from > 0 && keys[from - 1].cell == h) --from;
            to = position[i] + 1;
            while (to < n && keys[to].cell == h) ++to;
          } else {
            const auto range = std::equal_range(keys.begin(), keys.end(), Key{h, 0},
                                                [](const Key& u, const Key& v) { return u.cell < v.cell; });
            from = std::size_t(range.first - keys.begin());
            to = std::size_t(range.second - keys.begin());
          }
          try_range(from, to, i);  // the exact test rejects balls of other cells
        }
  }
  if (pairs.empty()) return 0;
  // In index order, each later ball joins the lowest earlier ball it is near that has not
  // itself joined another.
  std::sort(pairs.begin(), pairs.end());
  std::vector<std::uint32_t> same(n);
  for (std::uint32_t i = 0; i < n; ++i) same[i] = i;
  std::uint32_t snapped = 0;
  for (std::size_t k = 0; k < pairs.size();) {
    const std::uint32_t later = pairs[k].first;
    for (; k < pairs.size() && pairs[k].first == later; ++k) {
      const std::uint32_t earlier = pairs[k].second;
      if (same[earlier] == earlier && earlier < same[later]) same[later] = earlier;
    }
    if (same[later] != later) {
      const Ball& to = balls[same[later]];
      if (balls[later].c != to.c || balls[later].r != to.r) ++snapped;
      balls[later] = to;
    }
  }
  return snapped;
}

}  // namespace ballmesh::detail
