// SPDX-License-Identifier: GPL-3.0-or-later
#include "turned_triangles.h"

#include <algorithm>
#include <cmath>

namespace ballmesh::exporters::detail {

double unfold_turned_triangles(const VertexStreams& vs, GridVertexMoves& grid, double quantum, double reach) {
  const std::uint32_t nt = std::uint32_t(grid.triangle_count());
  double worst = 0;
  for (int pass = 0; pass < 4; ++pass) {
    bool changed = false;
    for (std::uint32_t t = 0; t < nt; ++t) {
      if (grid.good(t)) continue;
      // Flat with two corners on one point: the collapse's (or the merge pass's) to settle.
      // Flat with three distinct corners (in a line): moved like a turned one.
      if (grid.flat(t) && (grid.shared(vs.indices[3 * t]) || grid.shared(vs.indices[3 * t + 1]) ||
                           grid.shared(vs.indices[3 * t + 2])))
        continue;
      for (int k = 0; k < 3 && !grid.good(t); ++k) {
        const std::uint32_t i = vs.indices[3 * t + std::size_t(k)];
        const auto p = grid.position(i);
        const GridVertexMoves::Point base{std::int64_t(std::floor(p[0])), std::int64_t(std::floor(p[1])),
                                          std::int64_t(std::floor(p[2]))};
        // The cell's corners within reach, nearest first.
        std::vector<std::pair<double, GridVertexMoves::Point>> corners;
        for (int c = 0; c < 8; ++c) {
          const GridVertexMoves::Point g{base[0] + (c & 1), base[1] + ((c >> 1) & 1), base[2] + ((c >> 2) & 1)};
          const double d = std::hypot(double(g[0]) - p[0], double(g[1]) - p[1], double(g[2]) - p[2]);
          if (d * quantum <= reach) corners.push_back({d, g});
        }
        std::sort(corners.begin(), corners.end());
        for (const auto& [d, g] : corners)
          if (grid.try_move(i, g)) {
            worst = std::max(worst, d * quantum);
            changed = true;
            break;
          }
      }
    }
    if (!changed) break;
  }
  return worst;
}

}  // namespace ballmesh::exporters::detail
