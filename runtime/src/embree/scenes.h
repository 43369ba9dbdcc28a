// SPDX-License-Identifier: GPL-3.0-or-later
// The Embree objects the validator and the renderer share: a device with a triangle scene
// and a sphere scene, and first-hit queries. Private to runtime/src/embree/.
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <vector>

#include <ballmesh/status.h>

#include "detail/geometry.h"

namespace ballmesh::detail::embree {

struct Scenes {
  RTCDevice device = nullptr;
  RTCScene mesh = nullptr, spheres = nullptr;
  Scenes() = default;
  Scenes(const Scenes&) = delete;
  Scenes& operator=(const Scenes&) = delete;
  ~Scenes();
};

// Creates the device and both scenes (`positions` and `triangles` may be empty: no mesh
// scene). Coordinates go to Embree as floats: pass them recentred.
Status build_scenes(const std::vector<Ball>& balls, const std::vector<Vec3>& positions,
                    const std::vector<std::uint32_t>& triangles, Scenes& out);

struct Hit {
  bool hit = false;
  double t = 0;
  unsigned prim = 0;
  Vec3 normal;  // geometric, unit
};

Hit first_hit(RTCScene scene, const Vec3& origin, const Vec3& direction, double tnear = 0);

// Crossings of the line o + t·d, t > 0, with the mesh; hits at nearly the same t (a shared
// edge reported by both triangles) count once.
std::uint64_t crossings(RTCScene scene, const Vec3& o, const Vec3& d, double eps);

// Distance from p to the nearest point of the mesh scene's triangles (Embree point query
// with an exact closest-point test in double). Thread-safe.
double distance_to_mesh(RTCScene scene, const std::vector<Vec3>& positions,
                        const std::vector<std::uint32_t>& triangles, const Vec3& p);

}  // namespace ballmesh::detail::embree
