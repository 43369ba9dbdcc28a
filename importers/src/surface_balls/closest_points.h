// SPDX-License-Identifier: GPL-3.0-or-later
// Closest points on a triangle mesh (CGAL's AABB tree), queried for many points at once
// through the context's parallel_for.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <ballmesh/context.h>
#include <ballmesh/mesh.h>

namespace ballmesh::importers::surface {

struct Closest {
  std::array<double, 3> point{};
  std::uint32_t triangle = 0;  // of the mesh the tree was built on
  double distance = 0;
};

class ClosestPoints {
 public:
  // Degenerate triangles are left out: they have no closest point of their own.
  explicit ClosestPoints(const Mesh& mesh);
  ~ClosestPoints();
  ClosestPoints(const ClosestPoints&) = delete;
  ClosestPoints& operator=(const ClosestPoints&) = delete;

  // For each point of `points` (3 doubles each), its closest point on the mesh.
  std::vector<Closest> query(const ContextHooks& hooks, const std::vector<double>& points) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ballmesh::importers::surface
