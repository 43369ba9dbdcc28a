// SPDX-License-Identifier: GPL-3.0-or-later
#include "merged_vertices.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "grid_moves.h"

namespace ballmesh::exporters::detail {

constexpr double kMaxSteps = 4;  // the farthest a merged vertex moves, in steps
constexpr std::size_t kMaxGroup = 4;  // the most vertices moved at once (8^4 combinations)

double separate_merged_vertices(GridVertexMoves& grid, double quantum, double reach) {
  double worst = 0;
  const double steps = std::min(kMaxSteps, reach / quantum);
  if (!(steps > 0)) return 0;
  const double r2 = steps * steps;
  const std::int64_t r = std::int64_t(std::ceil(steps));
  // Up to four passes: a vertex that could not leave a point may be left alone there once
  // another has moved.
  for (int pass = 0; pass < 4; ++pass) {
    bool changed = false;
    for (std::uint32_t s = 0; s < grid.slot_count(); ++s) {
      const std::uint32_t i = grid.copies(s)[0];
      if (!grid.shared(i)) continue;
      const auto p = grid.position(i);
      const std::int64_t base[3] = {std::int64_t(std::floor(p[0])), std::int64_t(std::floor(p[1])),
                                    std::int64_t(std::floor(p[2]))};
      // Grid points within reach, nearest first (ties by point, for the same bytes).
      std::vector<std::pair<double, GridVertexMoves::Point>> near;
      for (std::int64_t x = base[0] - r; x <= base[0] + r + 1; ++x)
        for (std::int64_t y = base[1] - r; y <= base[1] + r + 1; ++y)
          for (std::int64_t z = base[2] - r; z <= base[2] + r + 1; ++z) {
            const double d2 = (double(x) - p[0]) * (double(x) - p[0]) + (double(y) - p[1]) * (double(y) - p[1]) +
                              (double(z) - p[2]) * (double(z) - p[2]);
            if (d2 <= r2) near.push_back({d2, GridVertexMoves::Point{x, y, z}});
          }
      std::sort(near.begin(), near.end());
      bool ok = false;
      // A move that makes the whole fan proper, else one that at least makes more of it
      // proper (in a cluster of three or more, each move parts one vertex from the rest).
      for (const auto& [d2, g] : near)
        if (grid.try_move(i, g)) {
          worst = std::max(worst, std::sqrt(d2) * quantum);
          changed = true;
          ok = true;
          break;
        }
      if (!ok)
        for (const auto& [d2, g] : near)
          if (grid.try_move(i, g, true)) {
            worst = std::max(worst, std::sqrt(d2) * quantum);
            changed = true;
            break;
          }
    }
    if (!changed) break;
  }
  // What single moves cannot part: a few vertices all on one point whose triangles are among
  // themselves (a void smaller than a step, a tetrahedron of four triangles), where one
  // vertex alone leaves every triangle flat. All of them move at once, each to a corner of
  // its own cell within reach, the combination nearest their positions (the largest
  // distance, then the sum) that makes every triangle around them proper.
  for (std::uint32_t s = 0; s < grid.slot_count(); ++s) {
    const std::uint32_t i = grid.copies(s)[0];
    if (!grid.shared(i)) continue;
    const std::vector<std::uint32_t> group = grid.slots_at(grid.stored(i));
    if (group.size() > kMaxGroup || group[0] != s) continue;
    std::vector<std::array<std::pair<double, GridVertexMoves::Point>, 8>> corners(group.size());
    for (std::size_t a = 0; a < group.size(); ++a) {
      const auto p = grid.position(grid.copies(group[a])[0]);
      for (int c = 0; c < 8; ++c) {
        const GridVertexMoves::Point g{std::int64_t(std::floor(p[0])) + (c & 1),
                                       std::int64_t(std::floor(p[1])) + ((c >> 1) & 1),
                                       std::int64_t(std::floor(p[2])) + ((c >> 2) & 1)};
        corners[a][std::size_t(c)] = {std::hypot(double(g[0]) - p[0], double(g[1]) - p[1], double(g[2]) - p[2]), g};
      }
    }
    struct Choice {
      double largest, sum;
      std::size_t code;  // base-8 digits: each vertex's corner
      bool operator<(const Choice& o) const {
        return largest != o.largest ? largest < o.largest : sum != o.sum ? sum < o.sum : code < o.code;
      }
    };
    std::size_t combinations = 1;
    for (std::size_t a = 0; a < group.size(); ++a) combinations *= 8;
    std::vector<Choice> choices;
    choices.reserve(combinations);
    for (std::size_t code = 0; code < combinations; ++code) {
      Choice c{0, 0, code};
      for (std::size_t a = 0, rest = code; a < group.size(); ++a, rest /= 8) {
        const double d = corners[a][rest % 8].first;
        c.largest = std::max(c.largest, d);
        c.sum += d;
      }
      if (c.largest <= steps) choices.push_back(c);
    }
    std::sort(choices.begin(), choices.end());
    std::vector<GridVertexMoves::Point> targets(group.size());
    for (const Choice& c : choices) {
      for (std::size_t a = 0, rest = c.code; a < group.size(); ++a, rest /= 8) targets[a] = corners[a][rest % 8].second;
      if (grid.try_move_group(group, targets)) {
        worst = std::max(worst, c.largest * quantum);
        break;
      }
    }
  }
  return worst;
}

}  // namespace ballmesh::exporters::detail
