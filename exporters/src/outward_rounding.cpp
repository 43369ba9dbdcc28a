// SPDX-License-Identifier: GPL-3.0-or-later
#include "outward_rounding.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace ballmesh::exporters::detail {

std::size_t push_outwards(GridVertexMoves& grid) {
  std::size_t moved = 0;
  for (std::uint32_t s = 0; s < grid.slot_count(); ++s) {
    const std::uint32_t i = grid.copies(s)[0];
    const GridVertexMoves::Range fan = grid.fan(i);
    if (grid.shared(i) || !std::all_of(fan.begin(), fan.end(), [&](std::uint32_t t) { return grid.good(t); }))
      continue;
    std::array<double, 3> normal{0, 0, 0};
    for (const std::uint32_t t : fan)
      for (int k = 0; k < 3; ++k) normal[std::size_t(k)] += grid.original_normal(t)[std::size_t(k)];
    const auto p = grid.position(i);
    const GridVertexMoves::Point now = grid.stored(i);
    auto along = [&](const GridVertexMoves::Point& g) {
      return (double(g[0]) - p[0]) * normal[0] + (double(g[1]) - p[1]) * normal[1] + (double(g[2]) - p[2]) * normal[2];
    };
    // Corners within √3/2 of a step, farthest out first (then nearest), better than now.
    std::vector<std::pair<double, GridVertexMoves::Point>> corners;
    const double here = along(now);
    for (int c = 0; c < 8; ++c) {
      const GridVertexMoves::Point g{std::int64_t(std::floor(p[0])) + (c & 1),
                                     std::int64_t(std::floor(p[1])) + ((c >> 1) & 1),
                                     std::int64_t(std::floor(p[2])) + ((c >> 2) & 1)};
      const double d2 = (double(g[0]) - p[0]) * (double(g[0]) - p[0]) + (double(g[1]) - p[1]) * (double(g[1]) - p[1]) +
                        (double(g[2]) - p[2]) * (double(g[2]) - p[2]);
      if (d2 <= 0.75 && along(g) > here) corners.push_back({-along(g), g});
    }
    std::sort(corners.begin(), corners.end());
    for (const auto& c : corners)
      if (grid.try_move(i, c.second)) {
        ++moved;
        break;
      }
  }
  return moved;
}

}  // namespace ballmesh::exporters::detail
