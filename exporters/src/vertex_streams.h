// SPDX-License-Identifier: GPL-3.0-or-later
// The vertex and index streams a glTF primitive stores, built from a ballmesh Mesh.
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh::exporters::detail {

struct VertexStreams {
  double origin[3] = {0, 0, 0};  // bounding-box centre, or the origin given; positions are relative to it
  double half_extent = 0;        // largest half side of the bounding box
  double diagonal = 0;
  std::vector<float> positions;  // 3 per vertex
  std::vector<float> normals;    // 3 per vertex, unit length; empty for NormalMode::None
  std::vector<std::uint32_t> balls;    // per vertex
  std::vector<std::uint32_t> source;   // per vertex: the mesh vertex it stores
  std::vector<std::uint32_t> indices;  // 3 per triangle
  std::size_t vertex_count() const { return positions.size() / 3; }
};

// `origin`, when given, replaces the box centre as the point positions are relative to (the
// box's extent and diagonal stay the mesh's own).
Status build_vertex_streams(const Mesh& mesh, const BallsView& balls, NormalMode normals,
                            VertexStreams& out, const double* origin = nullptr);

}  // namespace ballmesh::exporters::detail
