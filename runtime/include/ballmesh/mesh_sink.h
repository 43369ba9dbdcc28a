// SPDX-License-Identifier: GPL-3.0-or-later
// A receiver of a mesh that arrives in pieces, for meshes too large to hold (a tiled join,
// ballmesh/tiles.h): first the counts, then every vertex in order, then every triangle, each
// in chunks. The pieces are what a Mesh would hold, in its order and frame (mesh.h).
#pragma once

#include <cstddef>
#include <cstdint>

namespace ballmesh {

struct MeshSink {
  void* user = nullptr;
  // Each returns false to stop the sender, which then fails with StatusCode::Cancelled; the
  // sink keeps its own reason. Called from the sender's thread, in this order: begin once,
  // vertices until `vertex_count` have come, triangles until `triangle_count` have.
  bool (*begin)(void* user, std::uint64_t vertex_count, std::uint64_t triangle_count) = nullptr;
  // x, y, z and three vertex balls (Mesh::vertex_balls) per vertex.
  bool (*vertices)(void* user, const double* positions, const std::uint32_t* vertex_balls, std::size_t count) = nullptr;
  // Three vertex indices and the triangle's ball per triangle.
  bool (*triangles)(void* user, const std::uint32_t* indices, const std::uint32_t* triangle_ball,
                    std::size_t count) = nullptr;
};

}  // namespace ballmesh
