// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/contact_rule.h"

#include <array>
#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace ballmesh::detail {
namespace {

struct CellHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& k) const noexcept {
    std::uint64_t h = 1469598103934665603ull;
    for (const std::int64_t v : k) h = (h ^ std::uint64_t(v)) * 1099511628211ull;
    return std::size_t(h);
  }
};

}  // namespace

std::uint32_t snap_near_duplicates(std::vector<Ball>& balls) {
  if (balls.size() < 2) return 0;
  double rmax = 0;
  for (const Ball& b : balls) rmax = std::max(rmax, b.r);
  // Cells of twice the largest reach, so a search box spans at most 3 cells a side.
  const double cell = std::max(2 * kNearDuplicate * rmax, 1e-300);
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>, CellHash> grid;
  grid.reserve(balls.size());
  auto index = [&](double v) { return std::int64_t(std::clamp(std::floor(v / cell), -4e18, 4e18)); };
  std::uint32_t snapped = 0;
  for (std::uint32_t i = 0; i < balls.size(); ++i) {
    Ball& b = balls[i];
    // A match is within kNearDuplicate of the earlier ball's radius, which is at most a hair
    // larger than this one's: twice this reach finds them all.
    const double delta = 2 * kNearDuplicate * b.r;
    std::int64_t lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = index(b.c[k] - delta);
      hi[k] = index(b.c[k] + delta);
    }
    std::uint32_t same = kNone;
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
          const auto it = grid.find({x, y, z});
          if (it == grid.end()) continue;
          for (const std::uint32_t j : it->second) {
            const Ball& o = balls[j];
            const double reach = kNearDuplicate * o.r;  // the earlier ball's scale decides
            if (std::fabs(o.c.x - b.c.x) <= reach && std::fabs(o.c.y - b.c.y) <= reach &&
                std::fabs(o.c.z - b.c.z) <= reach && std::fabs(o.r - b.r) <= reach && j < same)
              same = j;
          }
        }
    if (same != kNone) {
      if (b.c != balls[same].c || b.r != balls[same].r) ++snapped;
      b = balls[same];
      continue;  // the first of a group stands for it
    }
    grid[{index(b.c.x), index(b.c.y), index(b.c.z)}].push_back(i);
  }
  return snapped;
}

}  // namespace ballmesh::detail
