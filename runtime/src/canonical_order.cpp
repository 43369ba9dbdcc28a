// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/canonical_order.h"

#include <algorithm>

#include "detail/geometry.h"

namespace ballmesh::detail {

void group_triangles_by_ball(std::vector<std::uint32_t>& triangles, std::vector<std::uint32_t>& triangle_ball) {
  const std::size_t n = triangle_ball.size();
  const std::size_t prefix = std::size_t(std::is_sorted_until(triangle_ball.begin(), triangle_ball.end()) -
                                         triangle_ball.begin());
  if (prefix == n) return;
  const std::size_t m = n - prefix;
  std::vector<std::uint32_t> order(m);
  for (std::size_t k = 0; k < m; ++k) order[k] = std::uint32_t(k);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
    return triangle_ball[prefix + x] < triangle_ball[prefix + y];
  });
  std::vector<std::uint32_t> tail(3 * m), tail_ball(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t t = prefix + order[k];
    tail_ball[k] = triangle_ball[t];
    for (int c = 0; c < 3; ++c) tail[3 * k + c] = triangles[3 * t + c];
  }
  // From the back: the larger ball goes last; on a tie the sorted part's triangle stays first.
  std::size_t i = prefix, j = m, w = n;
  while (j > 0) {
    --w;
    if (i > 0 && triangle_ball[i - 1] > tail_ball[j - 1]) {
      --i;
      triangle_ball[w] = triangle_ball[i];
      for (int c = 0; c < 3; ++c) triangles[3 * w + c] = triangles[3 * i + c];
    } else {
      --j;
      triangle_ball[w] = tail_ball[j];
      for (int c = 0; c < 3; ++c) triangles[3 * w + c] = tail[3 * j + c];
    }
  }
}

void put_in_canonical_order(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                            std::vector<std::uint32_t>& triangle_ball, std::vector<std::uint32_t>& vertex_balls) {
  group_triangles_by_ball(triangles, triangle_ball);
  // The returned mesh takes these arrays: without the slack of their growth in the patch
  // stage (a third of the loose 1M union's triangle array).
  triangles.shrink_to_fit();
  triangle_ball.shrink_to_fit();
  // Vertices: by first use in that order; any unused ones after them, to be dropped.
  std::vector<std::uint32_t> new_index(positions.size(), kNone);
  std::uint32_t next = 0;
  for (std::uint32_t& v : triangles) {
    if (new_index[v] == kNone) new_index[v] = next++;
    v = new_index[v];
  }
  const std::uint32_t used = next;
  for (std::uint32_t& x : new_index)
    if (x == kNone) x = next++;
  // Moved along the permutation's cycles, in place: new arrays of positions and balls were
  // 261 MB on top of the loose 1M union's mesh, the build's peak after its check. The vertex
  // at i goes to new_index[i]; the one it displaces is then at i, with its own target.
  for (std::uint32_t i = 0; i < new_index.size(); ++i)
    while (new_index[i] != i) {
      const std::uint32_t j = new_index[i];
      std::swap(positions[i], positions[j]);
      for (int k = 0; k < 3; ++k) std::swap(vertex_balls[3 * std::size_t(i) + k], vertex_balls[3 * std::size_t(j) + k]);
      std::swap(new_index[i], new_index[j]);
    }
  positions.resize(used);
  vertex_balls.resize(3 * std::size_t(used));
}

}  // namespace ballmesh::detail
