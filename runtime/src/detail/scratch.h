// SPDX-License-Identifier: GPL-3.0-or-later
// Buffers a Context keeps between builds, so repeated builds do not reallocate them.
#pragma once

#include <vector>

#include <ballmesh/context.h>

#include "detail/boundary_loops.h"
#include "detail/dual_complex.h"
#include "detail/mesh_self_check.h"
#include "detail/patch_tessellation.h"

namespace ballmesh {

struct Context::Scratch {
  std::vector<detail::Ball> balls;
  detail::DualComplex complex;
  std::vector<detail::Vec3> positions;
  std::vector<std::uint32_t> triangles;
  std::vector<std::uint32_t> triangle_ball;
  detail::ArcPoints arc_points;
  std::vector<detail::BallLoops> loops;
  detail::BoundaryBalls boundary_balls;
  detail::SelfCheckScratch check;
};

}  // namespace ballmesh
