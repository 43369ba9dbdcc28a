// SPDX-License-Identifier: GPL-3.0-or-later
#include "simplify/union_samples.h"

#include <algorithm>
#include <cmath>

#include "detail/parallel.h"

namespace ballmesh::detail {

UnionSamples sample_union_near_mesh(const ContextHooks& hooks, const BallGrid& grid, const std::vector<Vec3>& positions,
                                    const std::vector<std::uint32_t>& triangles,
                                    const std::vector<std::uint32_t>& triangle_ball, double spacing) {
  UnionSamples s;
  const std::size_t nt = triangles.size() / 3;
  std::vector<char> seen(positions.size(), 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = triangles[3 * t + std::size_t(k)];
      if (seen[v]) continue;
      seen[v] = 1;
      s.points.push_back(positions[v]);
      s.triangle.push_back(std::uint32_t(t));
    }
  // Triangles in blocks, each block's points kept apart and appended in block order: the
  // same samples however the blocks were shared out.
  const std::vector<Ball>& balls = grid.balls();
  constexpr std::size_t kBlock = 256;
  const std::size_t blocks = (nt + kBlock - 1) / kBlock;
  std::vector<UnionSamples> parts(blocks);
  parallel_for(hooks, blocks, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t k = b0; k < b1; ++k) {
      UnionSamples& part = parts[k];
      part = UnionSamples{};  // set, not added to: a block run again gives the same points
      for (std::size_t t = k * kBlock; t < std::min(nt, (k + 1) * kBlock); ++t) {
        const std::uint32_t ball = triangle_ball[t];
        if (ball >= balls.size()) continue;
        const Ball& b = balls[ball];
        const Vec3 &p0 = positions[triangles[3 * t]], &p1 = positions[triangles[3 * t + 1]],
                   &p2 = positions[triangles[3 * t + 2]];
        const double longest = std::max({glm::length(p1 - p0), glm::length(p2 - p1), glm::length(p0 - p2)});
        const int n = int(std::min(256.0, std::ceil(longest / spacing)));
        if (n < 2) continue;  // the corners are sampled already
        for (int i = 0; i <= n; ++i)
          for (int j = 0; i + j <= n; ++j) {
            if ((i == 0 && j == 0) || i == n || j == n) continue;  // corners
            const Vec3 p = p0 + (double(i) / n) * (p1 - p0) + (double(j) / n) * (p2 - p0);
            const Vec3 d = p - b.c;
            const double len = glm::length(d);
            if (!(len > 0)) continue;
            const Vec3 q = b.c + (b.r / len) * d;
            if (grid.covered_except(q, ball, ball, 1e-9)) continue;  // inside another ball: not boundary
            part.points.push_back(q);
            part.triangle.push_back(std::uint32_t(t));
          }
      }
    }
  });
  for (const UnionSamples& part : parts) {
    s.points.insert(s.points.end(), part.points.begin(), part.points.end());
    s.triangle.insert(s.triangle.end(), part.triangle.begin(), part.triangle.end());
  }
  return s;
}

}  // namespace ballmesh::detail
