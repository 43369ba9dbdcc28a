// SPDX-License-Identifier: GPL-3.0-or-later
// Balls as a glTF of sphere colliders and nothing else: one node per ball, placed at its
// centre, whose KHR_physics_rigid_bodies collider is a KHR_implicit_shapes sphere of its
// radius, under one root node "balls". What importers::import_balls_file reads back (the
// glTF sphere importer), and what a physics engine takes as a compound collider.
#pragma once

#include <string>

#include <ballmesh/balls.h>
#include <ballmesh/status.h>

namespace ballmesh::exporters {

// .glb (binary) or .gltf (JSON only: there is no buffer) by the extension; written to a
// temporary file and renamed into place.
[[nodiscard]] Status write_ball_colliders_gltf(const std::string& path, const BallsView& balls) noexcept;

}  // namespace ballmesh::exporters
