// SPDX-License-Identifier: GPL-3.0-or-later
// Buffers a Context keeps between builds, so repeated builds do not reallocate them.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include <ballmesh/context.h>

#include "detail/boundary_loops.h"
#include "detail/dual_complex.h"
#include "detail/mesh_self_check.h"
#include "detail/patch_tessellation.h"

namespace ballmesh {
namespace detail {

// Scratch for tiles built side by side: a tile takes one (or a new one) and gives it back, so
// the tiles after it reuse its buffers. Emptied before the join, which would otherwise hold
// them on top of its own peak.
class TileScratchPool {
 public:
  std::unique_ptr<Context::Scratch> take();
  void give(std::unique_ptr<Context::Scratch> scratch);
  void clear();

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<Context::Scratch>> free_;
};

}  // namespace detail

struct Context::Scratch {
  std::vector<detail::Ball> balls;
  detail::DualComplex complex;
  std::vector<detail::Vec3> positions;
  std::vector<std::uint32_t> triangles;
  std::vector<std::uint32_t> triangle_ball;
  detail::ArcPoints arc_points;
  detail::BallArcs ball_arcs;
  detail::BoundaryBalls boundary_balls;
  detail::SelfCheckScratch check;
  std::vector<detail::PatchJob> patch_jobs;  // a block of patches in flight, with their buffers
  detail::TileScratchPool tile_scratch;
};

}  // namespace ballmesh
