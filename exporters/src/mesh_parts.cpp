// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh_parts.h"

#include <algorithm>
#include <cmath>

namespace ballmesh::exporters::detail {

void part_mesh(const Mesh& mesh, const std::vector<std::uint32_t>& triangle_part, std::uint32_t part,
               std::vector<std::uint32_t>& index, Mesh& out) {
  out.clear();
  index.assign(mesh.vertex_count(), Mesh::no_ball);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (triangle_part[t] != part) continue;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = mesh.triangles[3 * t + c];
      if (index[v] == Mesh::no_ball) {
        index[v] = std::uint32_t(out.positions.size() / 3);
        out.positions.insert(out.positions.end(), mesh.positions.begin() + std::ptrdiff_t(3 * v),
                             mesh.positions.begin() + std::ptrdiff_t(3 * v + 3));
        if (!mesh.vertex_balls.empty())
          out.vertex_balls.insert(out.vertex_balls.end(), mesh.vertex_balls.begin() + std::ptrdiff_t(3 * v),
                                  mesh.vertex_balls.begin() + std::ptrdiff_t(3 * v + 3));
      }
      out.triangles.push_back(index[v]);
    }
    if (!mesh.triangle_ball.empty()) out.triangle_ball.push_back(mesh.triangle_ball[t]);
  }
}

void box_centre(const Mesh& mesh, double centre[3]) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], mesh.positions[3 * v + std::size_t(k)]);
      hi[k] = std::max(hi[k], mesh.positions[3 * v + std::size_t(k)]);
    }
  for (int k = 0; k < 3; ++k) centre[k] = mesh.vertex_count() ? 0.5 * (lo[k] + hi[k]) : 0.0;
}

}  // namespace ballmesh::exporters::detail
