// SPDX-License-Identifier: GPL-3.0-or-later
// A whole sphere for an isolated ball: an icosahedron, subdivided until close enough.
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <glm/geometric.hpp>

#include "detail/patch_tessellation.h"

namespace ballmesh::detail {

bool tessellate_sphere(const Ball& ball, MeshMode mode, double tolerance,
                       std::uint64_t max_triangles, std::vector<Vec3>& positions,
                       std::vector<std::uint32_t>& triangles) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> pts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : pts) p = glm::normalize(p);
  std::vector<std::uint32_t> tris = {0, 11, 5, 0, 5, 1,  0, 1, 7,   0, 7, 10, 0, 10, 11,
                                     1, 5, 9, 5, 11, 4,  11, 10, 2, 10, 7, 6, 7, 1, 8,
                                     3, 9, 4, 3, 4, 2,   3, 2, 6,   3, 6, 8,  3, 8, 9,
                                     4, 9, 5, 2, 4, 11,  6, 2, 10,  8, 6, 7,  9, 8, 1};
  // The largest gap between a face's plane and the sphere: 1 - |n̂·corner| on the unit sphere.
  auto worst_sagitta = [&]() {
    double worst = 0;
    for (std::size_t k = 0; k < tris.size(); k += 3) {
      const Vec3 n = glm::normalize(glm::cross(pts[tris[k + 1]] - pts[tris[k]],
                                               pts[tris[k + 2]] - pts[tris[k]]));
      worst = std::max(worst, 1.0 - std::fabs(glm::dot(n, pts[tris[k]])));
    }
    return worst * ball.r;
  };
  if (mode == MeshMode::Tolerance) {
    while (worst_sagitta() > tolerance) {
      if (4 * tris.size() / 3 > max_triangles) return false;
      std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
      auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
        const auto key = std::minmax(a, b);
        auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        pts.push_back(glm::normalize(pts[a] + pts[b]));
        const auto id = std::uint32_t(pts.size() - 1);
        mid.emplace(key, id);
        return id;
      };
      std::vector<std::uint32_t> next;
      next.reserve(tris.size() * 4);
      for (std::size_t k = 0; k < tris.size(); k += 3) {
        const std::uint32_t a = tris[k], b = tris[k + 1], c = tris[k + 2];
        const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
      }
      tris.swap(next);
    }
  }
  // A fixed rotation that puts no vertex on a coordinate axis or plane: balls tangent along
  // an axis (grids of equal balls) then do not get vertices at their contact point, which
  // would be two distinct vertices a hair apart.
  const double ca = std::cos(0.3), sa = std::sin(0.3), cb = std::cos(0.7), sb = std::sin(0.7),
               cc = std::cos(1.1), sc = std::sin(1.1);
  auto rotate = [&](Vec3 p) {
    p = {ca * p.x - sa * p.y, sa * p.x + ca * p.y, p.z};
    p = {cb * p.x + sb * p.z, p.y, -sb * p.x + cb * p.z};
    return Vec3(p.x, cc * p.y - sc * p.z, sc * p.y + cc * p.z);
  };
  const auto base = std::uint32_t(positions.size());
  for (const Vec3& p : pts) positions.push_back(ball.c + ball.r * rotate(p));
  for (std::uint32_t v : tris) triangles.push_back(base + v);
  return true;
}

}  // namespace ballmesh::detail
