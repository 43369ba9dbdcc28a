// SPDX-License-Identifier: GPL-3.0-or-later
// Whether two meshes are the same arrays, bit for bit (header only, for tests and benchmarks).
#pragma once

#include <ballmesh/mesh.h>

namespace ballmesh::test {

inline bool same_mesh(const Mesh& a, const Mesh& b) {
  return a.positions == b.positions && a.triangles == b.triangles && a.triangle_ball == b.triangle_ball &&
         a.vertex_balls == b.vertex_balls;
}

}  // namespace ballmesh::test
