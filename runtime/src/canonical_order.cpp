// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/canonical_order.h"

#include "detail/geometry.h"

namespace ballmesh::detail {

void put_in_canonical_order(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                            std::vector<std::uint32_t>& triangle_ball, std::vector<std::uint32_t>& vertex_balls,
                            std::size_t ball_count) {
  // Triangles: a stable counting sort by ball.
  const std::size_t nt = triangle_ball.size();
  std::vector<std::uint32_t> start(ball_count + 1, 0);
  for (const std::uint32_t b : triangle_ball) ++start[b + 1];
  for (std::size_t b = 0; b < ball_count; ++b) start[b + 1] += start[b];
  std::vector<std::uint32_t> sorted(3 * nt), sorted_ball(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t to = start[triangle_ball[t]]++;
    for (int c = 0; c < 3; ++c) sorted[3 * to + c] = triangles[3 * t + c];
    sorted_ball[to] = triangle_ball[t];
  }
  triangles.swap(sorted);
  triangle_ball.swap(sorted_ball);
  // The unsorted arrays go before the vertices' new arrays come: 16 bytes a triangle less in
  // the build's last steps, where unions with much exposed surface came to their peak.
  std::vector<std::uint32_t>().swap(sorted);
  std::vector<std::uint32_t>().swap(sorted_ball);
  // Vertices: by first use in that order.
  std::vector<std::uint32_t> new_index(positions.size(), kNone);
  std::uint32_t next = 0;
  for (std::uint32_t& v : triangles) {
    if (new_index[v] == kNone) new_index[v] = next++;
    v = new_index[v];
  }
  std::vector<Vec3> moved(next);
  std::vector<std::uint32_t> moved_balls(3 * std::size_t(next));
  for (std::size_t v = 0; v < positions.size(); ++v) {
    if (new_index[v] == kNone) continue;
    moved[new_index[v]] = positions[v];
    for (int k = 0; k < 3; ++k) moved_balls[3 * std::size_t(new_index[v]) + k] = vertex_balls[3 * v + k];
  }
  positions.swap(moved);
  vertex_balls.swap(moved_balls);
}

}  // namespace ballmesh::detail
