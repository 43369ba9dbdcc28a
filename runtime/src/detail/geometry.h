// SPDX-License-Identifier: GPL-3.0-or-later
// Plain geometric types shared by the mesher's stages (no CGAL here).
#pragma once

#include <cstdint>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace ballmesh::detail {

using Vec3 = glm::dvec3;

// A ball in the mesher's working frame (recentred on the input's bounding box).
struct Ball {
  Vec3 c;
  double r;
};

inline constexpr std::uint32_t kNone = 0xFFFFFFFFu;

}  // namespace ballmesh::detail
