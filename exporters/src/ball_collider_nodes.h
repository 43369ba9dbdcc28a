// SPDX-License-Identifier: GPL-3.0-or-later
// Balls as KHR_physics_rigid_bodies colliders whose geometry is a KHR_implicit_shapes sphere:
// one node per ball at its centre, under one root node.
#pragma once

#include <tiny_gltf.h>

#include <string>

#include <ballmesh/balls.h>

namespace ballmesh::exporters::detail {

// Adds the root node `root_name` (identity transform) with one child per ball, the sphere
// shapes to the model's KHR_implicit_shapes (after any it has) and both extensions to
// extensionsUsed. Returns the root node's index (the caller puts it in a scene).
int add_ball_collider_nodes(tinygltf::Model& model, const BallsView& balls, const std::string& root_name);

}  // namespace ballmesh::exporters::detail
