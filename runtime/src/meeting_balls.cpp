// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/meeting_balls.h"

#include <algorithm>
#include <cmath>

#include "detail/parallel.h"

namespace ballmesh::detail {
namespace {

// One level of the grid: its balls by cell (a counting sort), cells at least the level's
// largest diameter across, and no more cells than about twice its balls.
struct Level {
  Vec3 lo{0};
  double cell = 0, reach = 0;  // reach: the level's largest radius
  std::int64_t dims[3] = {0, 0, 0};
  std::vector<std::uint32_t> start, balls;
  std::int64_t coord(double x, int axis) const {
    // Clamped as a double first: a point far outside would overflow the integer.
    return std::int64_t(std::clamp(std::floor((x - lo[axis]) / cell), 0.0, double(dims[axis] - 1)));
  }
};

}  // namespace

void find_meeting_balls(const std::vector<Ball>& balls, const ContextHooks& hooks, MeetingBalls& out) {
  const std::size_t n = balls.size();
  out.offsets.assign(n + 1, 0);
  out.neighbours.clear();
  if (n < 2) return;
  // Levels by radius, fourfold apart from the median diameter up.
  std::vector<double> radii(n);
  for (std::size_t i = 0; i < n; ++i) radii[i] = balls[i].r;
  std::nth_element(radii.begin(), radii.begin() + std::ptrdiff_t(n / 2), radii.end());
  const double base = std::max(2.0 * radii[n / 2], 1e-300);
  std::vector<double>().swap(radii);
  constexpr std::uint32_t kMaxLevel = 40;
  std::vector<std::uint8_t> level(n);
  std::uint32_t top = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t l = 0;
    for (double size = base; size < 2.0 * balls[i].r && l < kMaxLevel; size *= 4) ++l;
    level[i] = std::uint8_t(l);
    top = std::max(top, l);
  }
  std::vector<Level> levels(top + 1);
  std::vector<std::size_t> count(top + 1, 0);
  std::vector<Vec3> lo(top + 1, Vec3(HUGE_VAL)), hi(top + 1, Vec3(-HUGE_VAL));
  for (std::size_t i = 0; i < n; ++i) {
    Level& L = levels[level[i]];
    L.reach = std::max(L.reach, balls[i].r);
    ++count[level[i]];
    lo[level[i]] = glm::min(lo[level[i]], balls[i].c);
    hi[level[i]] = glm::max(hi[level[i]], balls[i].c);
  }
  for (std::uint32_t l = 0; l <= top; ++l) {
    Level& L = levels[l];
    if (count[l] == 0) continue;
    const Vec3 size = hi[l] - lo[l];
    L.lo = lo[l];
    L.cell = std::max(2.0 * L.reach, 1e-300);
    // Coarser where the balls are sparse, so the cells stay about as many as the balls.
    const double volume = std::max(size.x, L.cell) * std::max(size.y, L.cell) * std::max(size.z, L.cell);
    L.cell = std::max(L.cell, std::cbrt(volume / (2.0 * double(count[l]))));
    std::int64_t cells = 1;
    for (int a = 0; a < 3; ++a) {
      L.dims[a] = std::int64_t(size[a] / L.cell) + 1;
      cells *= L.dims[a];
    }
    L.start.assign(std::size_t(cells) + 1, 0);
  }
  auto cell_of = [&](const Level& L, const Vec3& p) {
    return (L.coord(p.z, 2) * L.dims[1] + L.coord(p.y, 1)) * L.dims[0] + L.coord(p.x, 0);
  };
  for (std::size_t i = 0; i < n; ++i) {
    Level& L = levels[level[i]];
    ++L.start[std::size_t(cell_of(L, balls[i].c)) + 1];
  }
  for (Level& L : levels) {
    for (std::size_t c = 1; c < L.start.size(); ++c) L.start[c] += L.start[c - 1];
    L.balls.resize(L.start.empty() ? 0 : L.start.back());
  }
  {
    std::vector<std::vector<std::uint32_t>> fill(top + 1);
    for (std::uint32_t l = 0; l <= top; ++l) fill[l].assign(levels[l].start.begin(), levels[l].start.end());
    for (std::uint32_t i = 0; i < n; ++i) {
      Level& L = levels[level[i]];
      L.balls[fill[level[i]][std::size_t(cell_of(L, balls[i].c))]++] = i;
    }
  }

  // Each pair once, from the ball of the lower level (the lower index on a tie).
  constexpr std::size_t kBlock = 16384;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found(blocks);
  parallel_for(hooks, blocks, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      auto& pairs = found[b];
      pairs.clear();
      for (std::uint32_t i = std::uint32_t(b * kBlock); i < std::min(n, (b + 1) * kBlock); ++i) {
        const Ball& p = balls[i];
        for (std::uint32_t l = level[i]; l <= top; ++l) {
          const Level& L = levels[l];
          if (L.start.empty()) continue;
          const double reach = (p.r + L.reach) * (1 + 1e-9);
          const std::int64_t x0 = L.coord(p.c.x - reach, 0), x1 = L.coord(p.c.x + reach, 0);
          const std::int64_t y0 = L.coord(p.c.y - reach, 1), y1 = L.coord(p.c.y + reach, 1);
          const std::int64_t z0 = L.coord(p.c.z - reach, 2), z1 = L.coord(p.c.z + reach, 2);
          for (std::int64_t z = z0; z <= z1; ++z)
            for (std::int64_t y = y0; y <= y1; ++y) {
              const std::size_t row = std::size_t((z * L.dims[1] + y) * L.dims[0]);
              for (std::uint32_t k = L.start[row + std::size_t(x0)]; k < L.start[row + std::size_t(x1) + 1]; ++k) {
                const std::uint32_t j = L.balls[k];
                if (l == level[i] && j <= i) continue;
                const Ball& q = balls[j];
                const Vec3 d = p.c - q.c;
                const double meet = (p.r + q.r) * (1 + 1e-9);
                if (glm::dot(d, d) < meet * meet) pairs.emplace_back(i, j);
              }
            }
        }
      }
    }
  });
  for (const auto& pairs : found)
    for (const auto& [i, j] : pairs) {
      ++out.offsets[i + 1];
      ++out.offsets[j + 1];
    }
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.neighbours.resize(out.offsets.back());
  std::vector<std::uint64_t> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (const auto& pairs : found)
    for (const auto& [i, j] : pairs) {
      out.neighbours[fill[i]++] = j;
      out.neighbours[fill[j]++] = i;
    }
  parallel_for(hooks, n, 65536, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      std::sort(out.neighbours.begin() + std::ptrdiff_t(out.offsets[i]),
                out.neighbours.begin() + std::ptrdiff_t(out.offsets[i + 1]));
  });
}

}  // namespace ballmesh::detail
