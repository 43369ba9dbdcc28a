// SPDX-License-Identifier: GPL-3.0-or-later
// Whether two meshes are the same arrays, bit for bit, or the same but for where their
// vertices are (header only, for tests and benchmarks).
#pragma once

#include <algorithm>
#include <cmath>

#include <ballmesh/mesh.h>

namespace ballmesh::test {

inline bool same_mesh(const Mesh& a, const Mesh& b) {
  return a.positions == b.positions && a.triangles == b.triangles && a.triangle_ball == b.triangle_ball &&
         a.vertex_balls == b.vertex_balls;
}

// Whether two meshes have the same triangles, triangle balls and vertex balls; if so, the
// largest distance between a vertex of one and the same vertex of the other goes to `offset`.
inline bool same_but_positions(const Mesh& a, const Mesh& b, double& offset) {
  offset = 0;
  if (a.triangles != b.triangles || a.triangle_ball != b.triangle_ball || a.vertex_balls != b.vertex_balls ||
      a.positions.size() != b.positions.size())
    return false;
  for (std::size_t v = 0; v < a.positions.size(); v += 3) {
    const double dx = a.positions[v] - b.positions[v], dy = a.positions[v + 1] - b.positions[v + 1],
                 dz = a.positions[v + 2] - b.positions[v + 2];
    offset = std::max(offset, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return true;
}

}  // namespace ballmesh::test
