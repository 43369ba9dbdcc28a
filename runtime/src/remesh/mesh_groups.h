// SPDX-License-Identifier: GPL-3.0-or-later
// A group's mesh kept between frames, and the frame's mesh assembled from its groups in
// build_mesh's order.
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/mesh.h>

#include "remesh/ball_groups.h"
#include "remesh/rigid_motion.h"

namespace ballmesh::detail {

struct MeshGroup {
  std::vector<std::uint32_t> balls;  // input indices, ascending
  std::vector<double> xyzr;          // those balls (4 doubles each) where the mesh was built
  std::uint32_t anchors[3] = {0, 0, 0};
  double reach = 0;                  // of the balls around anchor 0's centre, built there
  Mesh mesh;                         // input coordinates; ball numbers are input indices
  BuildStats stats;                  // of its build
  bool movable = false;              // no filled void (a void's box would not follow a turn)
  // What its build's triangles depend on besides the balls: the mode, the tolerance, and
  // the diagonal through the sliver bound, kSliverArea · min(r, 1e-2 of the diagonal)²
  // (mesh_self_check.h), which a larger diagonal raises for balls above 1e-2 of it.
  MeshMode mode = MeshMode::Tolerance;
  double tolerance = 0;
  double largest_radius = 0, sliver_scale = 0;  // sliver_scale: min(largest radius, 1e-2 diagonal)
  bool above_any_sliver_bound = false;          // every triangle above kSliverArea · r², twice
  // This frame.
  RigidMotion motion;
  std::vector<std::uint32_t> new_index;  // its vertices' numbers in the frame's mesh
};

// The group of `balls` (ascending input indices, at `now`'s centres and radii) whose mesh,
// built of those balls alone and numbered by position in `balls`, is already in out.mesh: its
// ball numbers become input indices.
void keep_group(const std::vector<std::uint32_t>& balls, const std::vector<double>& now, const BuildStats& stats,
                MeshMode mode, double diagonal, MeshGroup& out);

// Whether the group's triangles are as a build now must make them: the same mode, a tolerance
// no coarser than `tolerance`, and no triangle below the sliver bound `diagonal` sets.
bool fine_enough(const MeshGroup& group, MeshMode mode, double tolerance, double diagonal);

// The sphere around a kept group's balls where they are now (its motion applied).
BallSphere moved_sphere(const MeshGroup& group, double tolerance);

// The frame's mesh from its groups (each with its motion): triangles by ball ascending, each
// ball's in its group's order, vertices numbered by first use: build_mesh's order, since each
// group's mesh is in it. `ball_group` and `ball_first` are scratch, one per input ball.
void assemble_groups(std::vector<MeshGroup*>& groups, std::size_t balls, std::vector<std::uint32_t>& ball_group,
                     std::vector<std::uint32_t>& ball_first, Mesh& out);

// build_mesh's counts for the whole from the groups' (every count is a sum over components).
void add_group_stats(const BuildStats& group, BuildStats& total);

}  // namespace ballmesh::detail
